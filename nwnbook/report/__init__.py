"""The book's report layer: figure style and the figure functions the chapters call.

Everything here reads results (:mod:`nwnbook.pipeline`) and draws them with
matplotlib; nothing computes a model quantity.
"""
