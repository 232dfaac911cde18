"""The report of a `wadc reproduce` run folder: Section V of the paper from its CSVs.

tools/section5_report.py is the command; its docstring lists what it reads and writes. The
modules, each on one part of the report:
  paper        the paper's studies, designs, figures' captions and axes
  words        numbers in words, and the 1 % below which a difference is no difference
  inputs       reading and validating the run folder's inputs (InputError names file
               and field); the runs of a study grouped by level and design
  paired       paired differences by scenario: paired t and bootstrap intervals
  tables       Table III, Rc and the design table's margins and gains
  figures      Figs. 3-14, each with the CSV of its data as plotted
  claims       the paper's claims and the project's findings, each with its rule
  diagnostics  why this model differs from the paper: computed numbers and their rules
  reasons      which diagnostics explain a claim that does not hold
  output       CSV and markdown tables, files written atomically
  report       report.md
"""
