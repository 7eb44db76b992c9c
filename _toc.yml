format: jb-book
root: book/intro
chapters:
  - file: book/model
  - file: book/reproduction
