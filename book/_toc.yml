# Table of contents. Chapters under generated/ are notebooks/<name>.md
# executed by the workflow (git-ignored); the others are prose in book/.
# Chapters are numbered, so the book's figures and tables are numbered per
# chapter ("Fig. 4.2") and never read as the paper's ("the paper's Fig. 17").
format: jb-book
root: intro
parts:
  - caption: The study
    numbered: true
    chapters:
      - file: generated/findings
      - file: generated/methodology
      - file: generated/models
      - file: generated/parameters
  - caption: Inputs
    numbered: true
    chapters:
      - file: generated/cycle
      - file: generated/road
  - caption: Experiments and results
    numbered: true
    chapters:
      - file: generated/doe
      - file: generated/sizing
      - file: generated/results
      - file: generated/paper_numbers
      - file: generated/comfort
      - file: generated/families
      - file: generated/loads
  - caption: About this reproduction
    numbered: true
    chapters:
      - file: deviations
      - file: developer
      - file: api
        sections:
          - file: api/components
          - file: api/model
          - file: api/inputs
          - file: api/experiments
          - file: api/studies
          - file: api/running
      - file: bibliography
