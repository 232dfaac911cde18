#!/usr/bin/python3
"""Section V of the paper (numerical tests) from the CSVs of a `wadc reproduce` run.

Usage: tools/section5_report.py RUN_DIR [--design-table FILE]

Reads in RUN_DIR (every input may be absent; what depends on it then says "not run"):
  study.yaml                      the study file the run was made with (else the shipped
                                  scenarios/reproduce/section5.yaml): its studies, trace
                                  captions and offline formulation
  manifest.json                   the run's settings, printed at the top of the report
  results/<study>.csv             one row per (scenario, design) of the studies delay,
                                  tolerance, operating_point, packet_loss, packet_loss_slot
  traces/<fig>.csv + .json        bus-3 frequency deviation of Figs. 4-7, 11 and 13
  modes.csv                       closed-loop modes in [0.1, 2] Hz per design (Table III)
  curves/<design>.curve.csv       training curves of SG, SG-Risk, VSC, VSC-Risk (Fig. 3),
  curves/no-wadc.json             and the no-WADC cost drawn as their baseline
  rc.csv                          each design's R0, Rc +- its standard error, c and lambda
  dds.csv                         scenarios rerun in-process, lockstep and realtime
  sets/<set>/index.csv            each scenario's draws: its disturbance seed, the links' u
                                  (delay_u) and the lines out (branches_out), ';'-separated;
                                  the sets share them scenario by scenario, so every
                                  comparison is a paired difference with a 95 % CI
and outside RUN_DIR, for the diagnostics of the claims that do not hold:
  the gain files manifest.json names ("designs" -> <design> -> "gain"): comma-separated
      numbers, no header, one row per control input (a relative path is taken from RUN_DIR,
      then from the repository root)
  scenarios/gains/design-table.json of the repository this file is in (the folder above
      tools/): the designs' delay margins; --design-table FILE reads another (the tests'
      synthetic one)
Writes, each file atomically (a temporary name in the same folder, then os.replace):
  figures/figN.png, figures/figN.csv   Figs. 3-14 and the data of each as plotted
  claims.csv                      id,source,claim,paper,project,holds,evidence,reason,
                                  decisive,reason_line,formulation: the paper's claims
                                  (source "paper", once per formulation of the risk designs:
                                  gain-following, then offline with the offline twins
                                  standing in)
                                  and the project's own findings ("project") judged on this
                                  run's numbers by the rule each one states; reason, for a
                                  claim that does not hold, the diagnostics that explain it
                                  (empty when it holds or was not run); decisive, the
                                  comparison that fails (else the first) with its paired CI;
                                  reason_line, the reason in a line
  table3-full.csv                 every mode of modes.csv (design, eigenvalue, frequency,
                                  damping, inter_area) and in_table3: whether Table III
                                  shows it (a design's five lowest in 0.1-2 Hz)
  report.md                       a title, a two-line header, the summary table (the
                                  paper's claims, then the project's findings apart), the
                                  settings, why this model differs from the paper (the
                                  diagnostics, each a computed number and its rule),
                                  figures, Table III, Rc, the DDS runs, and an appendix
                                  with every claim in full; no table cell over 300
                                  characters
Every number in the outputs is computed from the inputs. Runs that lost synchronism are
counted and shown (in the box plots' labels, the bands' legends, the claims), never dropped.
A malformed input (missing column, a non-number, in a gain file or the design table too)
stops the tool with the file, column and line named, exit status 2. An absent input is no
error: a diagnostic that needs it says which file is missing.

The work is done by the package tools/section5/ (its __init__ lists the modules).
"""
import argparse
import sys
from pathlib import Path

from section5.claims import CLAIM_HEADER, FORMULATION, HOLDS, PAPER, SOURCE, make_claims
from section5.diagnostics import make_diagnostics
from section5.figures import make_figures
from section5.inputs import DESIGN_TABLE, InputError, load_inputs
from section5.output import csv_text, write_atomic
from section5.paper import use_study
from section5.report import report
from section5.tables import FULL_SPECTRUM, full_spectrum_text


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("run_dir", type=Path, help="the folder `wadc reproduce` wrote")
    parser.add_argument("--design-table", type=Path, default=DESIGN_TABLE,
                        help="the designs' delay margins (default: %(default)s)")
    args = parser.parse_args(argv)
    run = args.run_dir
    if not run.is_dir():
        print(f"section5_report.py: {run}: not a folder", file=sys.stderr)
        return 2
    try:
        if (run / "study.yaml").is_file():  # the study the run was made with
            use_study(run / "study.yaml")
    except ValueError as e:
        print(f"section5_report.py: {e}", file=sys.stderr)
        return 2
    try:
        inputs = load_inputs(run, args.design_table)
    except InputError as e:
        print(f"section5_report.py: {e if e.external else f'{run}/{e}'}", file=sys.stderr)
        return 2
    figures = make_figures(inputs, run / "figures")
    diagnostics = make_diagnostics(inputs)
    claims = make_claims(inputs, diagnostics)
    write_atomic(run / "claims.csv", csv_text(CLAIM_HEADER, claims))
    if inputs.modes is not None:
        write_atomic(run / FULL_SPECTRUM, full_spectrum_text(inputs))
    write_atomic(run / "report.md", report(run, inputs, figures, claims, diagnostics))
    drawn = sum(not f.not_run for f in figures)
    # The paper's claims, as the report's header counts them; the project's findings apart.
    def held(formulation):
        h = [c[HOLDS] for c in claims if c[SOURCE] == PAPER and c[FORMULATION] == formulation]
        return f"{h.count('yes')} hold, {h.count('no')} do not, {h.count('not run')} not run"
    print(f"{run}: {drawn}/{len(figures)} figures, the paper's claims: {held('gain-following')} "
          f"(offline statistics: {held('offline')}); report.md written")
    return 0


if __name__ == "__main__":
    sys.exit(main())
