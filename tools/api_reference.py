"""Sphinx extension of the book's API reference (``book/api.md``), loaded through
``sphinx.local_extensions`` in ``_config.yml``.

``book/api.md`` runs a recursive ``autosummary`` over the ``nwnbook`` package, which
writes one stub page per module into ``book/api/`` (git-ignored) when the builder
starts, and autodoc renders the docstrings (numpydoc style, read by napoleon). This
extension adjusts four things:

- It empties ``book/api/`` just before autosummary regenerates it. Autosummary
  overwrites the stubs of the modules that exist but never removes the stub of a module
  that was renamed or deleted, and such a stale page would break a nitpicky build (its
  module no longer imports, and it is in no toctree).
- It makes autosummary take a dotted name that is both a package attribute and a
  sub-module as the sub-module. ``nwnbook/__init__.py`` re-exports the function
  ``simulate`` of the module ``nwnbook.simulate``; autosummary, which tries
  ``getattr(package, name)`` first, would document the function in place of the
  module and leave the module's classes without a page.
- It keeps napoleon away from the docstrings of module data, attributes and
  properties. Napoleon reads their first line as Google style ``type: description``,
  so a prose docstring such as "NRMSE given to a diverged run: above ..." would show
  "NRMSE given to a diverged run" as the type. The package writes these docstrings as
  prose (the types are annotations), so they are left as written.
- It teaches autosummary's first-sentence summaries (the tables of each module page)
  that "Eq." and "Fig." are abbreviations, as "e.g." already is, so "the state
  equation (paper Eq. 1) and ..." is not cut after "Eq.".
"""

from __future__ import annotations

import importlib
import importlib.util
import shutil
from pathlib import Path
from types import ModuleType

STUB_DIR = "api"  # relative to the source root, as the ``:toctree:`` of book/api.md
PROSE_DOCSTRINGS = {"attribute", "data", "property"}
ABBREVIATIONS = ("Eq.", "Eqs.", "Fig.", "Figs.")


def _clear_stubs(app) -> None:
    stubs = Path(app.srcdir) / app.config.api_stub_dir
    if stubs.is_dir() and not stubs.is_symlink():
        shutil.rmtree(stubs)


def _prefer_submodules() -> None:
    from sphinx.ext import autosummary

    original = autosummary._import_by_name
    if getattr(original, "prefers_submodules", False):
        return

    def _import_by_name(name: str, grouped_exception: bool = True):
        found = original(name, grouped_exception=grouped_exception)
        if "." in name and not isinstance(found[0], ModuleType):
            try:
                spec = importlib.util.find_spec(name)
            except (ImportError, ValueError):  # the parent is not a package
                spec = None
            if spec is not None:
                return importlib.import_module(name), None, name
        return found

    _import_by_name.prefers_submodules = True
    autosummary._import_by_name = _import_by_name


def _summary_abbreviations() -> None:
    from sphinx.ext import autosummary

    known = tuple(autosummary.WELL_KNOWN_ABBREVIATIONS)
    autosummary.WELL_KNOWN_ABBREVIATIONS = known + tuple(a for a in ABBREVIATIONS if a not in known)


def _napoleon_except_prose(app) -> None:
    from sphinx.ext import napoleon

    event = "autodoc-process-docstring"
    for listener in list(app.events.listeners.get(event, [])):
        if listener.handler is napoleon._process_docstring:
            app.disconnect(listener.id)

    def process(app, what, name, obj, options, lines):
        if what not in PROSE_DOCSTRINGS:
            napoleon._process_docstring(app, what, name, obj, options, lines)

    app.connect(event, process)


def setup(app):
    app.setup_extension("sphinx.ext.autosummary")
    app.setup_extension("sphinx.ext.napoleon")
    _prefer_submodules()
    _summary_abbreviations()
    _napoleon_except_prose(app)
    app.add_config_value("api_stub_dir", STUB_DIR, "env")
    # autosummary generates its stubs on builder-inited at the default priority (500).
    app.connect("builder-inited", _clear_stubs, priority=400)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
