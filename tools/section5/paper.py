"""What Section V of the paper has: its studies, designs and figures' axes and captions.

The studies' names, the trace figures' captions and the offline formulation's designs come
from the study file `wadc reproduce` ran (its copy RUN/study.yaml, else the shipped
scenarios/reproduce/section5.yaml): `use_study` fills them in place, so every module that
imported them sees the run's."""
from pathlib import Path

import yaml

STUDY_FILE = Path(__file__).resolve().parents[2] / "scenarios/reproduce/section5.yaml"
STUDIES = []        # results/<study>.csv, in the study file's order
TRACE_FIGURES = {}  # figure -> caption
# The paper's formulation of each risk design (statistics of xi' frozen at the start gain):
# every claim is judged twice, the second time with these standing in for their twins.
OFFLINE = {}
TRAINED = ("SG", "SG-Risk", "VSC", "VSC-Risk")
GAIN_FOLLOWING = "gain-following"  # the project's: each gain its own statistics
FORMULATIONS = ((GAIN_FOLLOWING, {}), ("offline", OFFLINE))
DESIGN_ORDER = ("no-WADC", "SG", "SG-Risk", "VSC", "VSC-Risk", "DC-15", "DC-30",
                "VSC-Risk-c0.2", "VSC-Risk-c0.4", "VSC-Risk-c0.8", "VSC-OP", "VSC-Risk-OP",
                "VSC-PL", "VSC-Risk-PL")  # then the offline designs
DDS_RUNS = ("in-process", "lockstep", "realtime")
LEVEL_AXIS = {"delay": "maximum delay h_max (s)", "tolerance": "c / Rc(VSC)",
              "operating_point": "VSC injection perturbation (%)",
              "packet_loss": "packet-loss probability p",
              "packet_loss_slot": "packet-loss probability p"}
# Which loss model each packet-loss study is (core/experiments/test_sets.hpp), for the
# legend of Fig. 14.
LOSS_MODEL = {"packet_loss": "link model: each link's packet lost per step",
              "packet_loss_slot": "slot model (Sec. V-D): one draw per step"}
METRIC_LABEL = {"objective": "LQR objective", "state_cost": "state cost",
                "msfd_coi_hz2": "MSFD, COI frequency (Hz²)",
                "peak_bus3_hz": "peak bus-3 deviation (Hz)"}
# Table III as the paper shows it: per design, this many modes of this band (Hz).
TABLE3_MODES = 5
TABLE3_BAND_HZ = (0.1, 2.0)

# The figures of one scenario's per-step trace (traces/<fig>.csv), with their captions.
TRACE_FIGURES = {
    "fig4": "Frequency deviation of VSC-Risk against the delay-compensator designs DC-15 "
            "and DC-30 (h_max = 0.10 s).",
    "fig5": "Frequency deviation of VSC-Risk for different maximum delays.",
    "fig6": "Frequency deviation of VSC and VSC-Risk.",
    "fig7": "Frequency deviation of SG-Risk and VSC-Risk.",
    "fig11": "Frequency deviation of VSC-OP and VSC-Risk-OP on a perturbed operating point.",
    "fig13": "Frequency deviation of VSC-PL and VSC-Risk-PL at a 5 % probability of "
             "packet losses.",
}

# The difference panel under each trace figure: (minuend, subtrahend) columns of
# traces/<fig>.csv (matched ignoring case), the risk design or the larger delay first.
TRACE_DIFFERENCES = {
    "fig4": (("VSC-Risk", "DC-15"), ("VSC-Risk", "DC-30")),
    "fig5": (("h_max=0.06", "h_max=0.02"), ("h_max=0.10", "h_max=0.02")),
    "fig6": (("VSC-Risk", "VSC"),),
    "fig7": (("VSC-Risk", "SG-Risk"),),
    "fig11": (("VSC-Risk-OP", "VSC-OP"),),
    "fig13": (("VSC-Risk-PL", "VSC-PL"),),
}

# Where this project departs from the paper: (what, how and why in a line, the repository
# file that justifies it, the heading's anchor there). The report's deviations box lists
# them, each with its link.
DEPARTURES = (
    ("weights", "Q = I, R = 100 I instead of the paper's Q = R = I: under R = I the optimum "
     "destabilizes the 6th-order test plant", "docs/training-format.md", "weights"),
    ("units", "per unit on 100 MVA, speed deviation in rad/s electrical; the paper's SGDmax "
     "settings do not converge in these units", "docs/results.md", "the-shipped-designs"),
    ("optimizer", "L-BFGS with the exact gradient, run to convergence, instead of 15,000 "
     "SGDmax (ZOPG) iterations", "docs/training-format.md",
     "converged-designs-optimizer-lbfgs"),
    ("risk statistics", "the shipped risk designs' statistics of ξ′ follow the gain (each "
     "gain its own W, m4); the paper's offline statistics, kept fixed at the start gain, run "
     "beside them as the -offline designs, and every claim is judged for both",
     "docs/training-format.md", "the-risks-statistics-follow-the-gain"),
    ("exciter model", "the paper's exciter (eq. 1d) on the 6th-order test plant, regulating "
     "V_q; with it the open loop is unstable", "docs/scenario-format.md", "plant"),
    ("disturbance size", "a one-step impulse of N(0, 1 pu²) on every SG's exciter reference, "
     "the training's x0 (`impulse_amplitude_pu` 1)", "docs/reproduce.md",
     "the-test-sets-setsset"),
)


def use_study(path):
    """The studies, trace captions and offline designs of the study file at path."""
    try:
        study = yaml.safe_load(Path(path).read_text())
        studies = [s["name"] for s in study["studies"]]
        captions = {t["figure"]: " ".join(t["caption"].split()) for t in study["traces"]}
        offline = dict((study.get("formulations") or {}).get("offline") or {})
    except (OSError, yaml.YAMLError, KeyError, TypeError) as e:
        raise ValueError(f"{path}: not a study file ({e})") from None
    STUDIES[:] = studies
    TRACE_FIGURES.clear()
    TRACE_FIGURES.update(captions)
    OFFLINE.clear()
    OFFLINE.update(offline)


use_study(STUDY_FILE)
