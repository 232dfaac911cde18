"""What Section V of the paper has: its studies, designs and figures' axes and captions."""

STUDIES = ("delay", "tolerance", "operating_point", "packet_loss", "packet_loss_slot")
TRAINED = ("SG", "SG-Risk", "VSC", "VSC-Risk")
DESIGN_ORDER = ("no-WADC", "SG", "SG-Risk", "VSC", "VSC-Risk", "DC-15", "DC-30",
                "VSC-Risk-c0.4", "VSC-Risk-c0.8", "VSC-OP", "VSC-Risk-OP", "VSC-PL",
                "VSC-Risk-PL")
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
