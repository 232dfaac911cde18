# Section V of the paper as data: the designs, the test sets, the studies (which designs run
# on which sets), the trace figures and the profiles of `wadc reproduce` (docs/reproduce.md,
# "The study file"). `wadc reproduce --study FILE` runs another file of this format;
# tools/section5_report.py reads this one for the studies' names, the trace figures'
# captions and the formulations the claims are judged in. Paths are relative to this file.
case: ../cases/ieee68.yaml
gains: ../gains  # <gain>.csv, .curve.csv and .evaluation.json of each design

# A design: its gain (a stem in the gains folder; none: no WADC), the training scenario that
# makes it and the one whose c and losses judge it (a neutral design at its risk twin's), and
# a delay compensator around the gain (its relative delay-estimation error and seed).
designs:
  - {name: no-WADC}
  - {name: SG, gain: sg, train: ../train/sg.yaml, judged_by: ../train/sg-risk.yaml}
  - {name: SG-Risk, gain: sg-risk, train: ../train/sg-risk.yaml}
  - {name: VSC, gain: vsc, train: ../train/vsc.yaml, judged_by: ../train/vsc-risk.yaml}
  - {name: VSC-Risk, gain: vsc-risk, train: ../train/vsc-risk.yaml}
  - {name: SG-Risk-offline, gain: sg-risk-offline, train: ../train/sg-risk-offline.yaml}
  - {name: VSC-Risk-offline, gain: vsc-risk-offline, train: ../train/vsc-risk-offline.yaml}
  - {name: DC-15, gain: vsc, compensator: {max_relative_error: 0.15, seed: 15}}
  - {name: DC-30, gain: vsc, compensator: {max_relative_error: 0.30, seed: 30}}
  - {name: VSC-Risk-c0.2, gain: vsc-risk-c0.2, train: ../train/extra/vsc-risk-c0.2.yaml}
  - {name: VSC-Risk-c0.4, gain: vsc-risk-c0.4, train: ../train/extra/vsc-risk-c0.4.yaml}
  - {name: VSC-Risk-c0.8, gain: vsc-risk-c0.8, train: ../train/extra/vsc-risk-c0.8.yaml}
  - {name: VSC-Risk-offline-c0.2, gain: vsc-risk-offline-c0.2,
     train: ../train/extra/vsc-risk-offline-c0.2.yaml}
  - {name: VSC-Risk-offline-c0.4, gain: vsc-risk-offline-c0.4,
     train: ../train/extra/vsc-risk-offline-c0.4.yaml}
  - {name: VSC-Risk-offline-c0.8, gain: vsc-risk-offline-c0.8,
     train: ../train/extra/vsc-risk-offline-c0.8.yaml}
  # Trained with the statistics at delays U[0, 0.2 s] (c = 0.6 Rc(VSC) there).
  - {name: VSC-Risk-h0.2, gain: vsc-risk-h0.2, train: ../train/extra/vsc-risk-h0.2.yaml}
  - {name: VSC-Risk-offline-h0.2, gain: vsc-risk-offline-h0.2,
     train: ../train/extra/vsc-risk-offline-h0.2.yaml}
  - {name: VSC-OP, gain: vsc}
  - {name: VSC-Risk-OP, gain: vsc-risk}
  - {name: VSC-Risk-offline-OP, gain: vsc-risk-offline}
  - {name: VSC-PL, gain: vsc}
  - {name: VSC-Risk-PL, gain: vsc-risk-pl, train: ../train/extra/vsc-risk-pl.yaml}
  - {name: VSC-Risk-offline-PL, gain: vsc-risk-offline-pl,
     train: ../train/extra/vsc-risk-offline-pl.yaml}
# Without these nothing runs: every figure compares them.
required: [SG, SG-Risk, VSC, VSC-Risk]
# The paper's formulation of each risk design, standing in for it when the claims are
# judged a second time (tools/section5_report.py).
formulations:
  offline: {SG-Risk: SG-Risk-offline, VSC-Risk: VSC-Risk-offline,
            VSC-Risk-c0.2: VSC-Risk-offline-c0.2, VSC-Risk-c0.4: VSC-Risk-offline-c0.4,
            VSC-Risk-c0.8: VSC-Risk-offline-c0.8, VSC-Risk-OP: VSC-Risk-offline-OP,
            VSC-Risk-PL: VSC-Risk-offline-PL, VSC-Risk-h0.2: VSC-Risk-offline-h0.2}

# The test sets, all drawn from the run's seed: scenario n is the same draw in every set
# (core/experiments/test_sets.hpp). kind: delay (links U[0, max_delay_s]), operating_point
# (the VSCs' injections perturbed by percent, lines out) or packet_loss (loss per link and
# step, or one draw per step for all links with slot_losses).
sets:
  - {name: delay-0.02, kind: delay, max_delay_s: 0.02}
  - {name: delay-0.06, kind: delay, max_delay_s: 0.06}
  - {name: delay-0.10, kind: delay, max_delay_s: 0.10}
  # On past the designs' delay margins (0.19-0.22 s, design-table.md): where does the risk
  # constraint pay?
  - {name: delay-0.15, kind: delay, max_delay_s: 0.15}
  - {name: delay-0.20, kind: delay, max_delay_s: 0.20}
  - {name: delay-0.25, kind: delay, max_delay_s: 0.25}
  - {name: delay-0.30, kind: delay, max_delay_s: 0.30}
  - {name: op-1, kind: operating_point, max_delay_s: 0.10, percent: 1}
  - {name: op-5, kind: operating_point, max_delay_s: 0.10, percent: 5}
  - {name: op-10, kind: operating_point, max_delay_s: 0.10, percent: 10}
  - {name: pl-2.5, kind: packet_loss, max_delay_s: 0.10, loss: 0.025}
  - {name: pl-5, kind: packet_loss, max_delay_s: 0.10, loss: 0.05}
  - {name: pl-7.5, kind: packet_loss, max_delay_s: 0.10, loss: 0.075}
  - {name: pl-10, kind: packet_loss, max_delay_s: 0.10, loss: 0.10}
  - {name: pl-slot-2.5, kind: packet_loss, max_delay_s: 0.10, loss: 0.025, slot_losses: true}
  - {name: pl-slot-5, kind: packet_loss, max_delay_s: 0.10, loss: 0.05, slot_losses: true}
  - {name: pl-slot-7.5, kind: packet_loss, max_delay_s: 0.10, loss: 0.075, slot_losses: true}
  - {name: pl-slot-10, kind: packet_loss, max_delay_s: 0.10, loss: 0.10, slot_losses: true}

# A study runs every design on every scenario of its sets into results/<name>.csv. A run's
# level is its set's (h_max, percent or loss), or the design's where one is given (the risk
# tolerance c / Rc(VSC)).
studies:
  - name: delay
    sets: [delay-0.02, delay-0.06, delay-0.10, delay-0.15, delay-0.20, delay-0.25, delay-0.30]
    designs: [no-WADC, SG, SG-Risk, VSC, VSC-Risk, DC-15, DC-30, SG-Risk-offline,
              VSC-Risk-offline, VSC-Risk-h0.2, VSC-Risk-offline-h0.2]
  - name: tolerance
    sets: [delay-0.10]
    designs: [{design: VSC-Risk-c0.2, level: 0.2}, {design: VSC-Risk-c0.4, level: 0.4},
              {design: VSC-Risk, level: 0.6}, {design: VSC-Risk-c0.8, level: 0.8},
              {design: VSC-Risk-offline-c0.2, level: 0.2},
              {design: VSC-Risk-offline-c0.4, level: 0.4},
              {design: VSC-Risk-offline, level: 0.6},
              {design: VSC-Risk-offline-c0.8, level: 0.8}]
  - name: operating_point
    sets: [op-1, op-5, op-10]
    designs: [VSC-OP, VSC-Risk-OP, VSC-Risk-offline-OP]
  - name: packet_loss
    sets: [pl-2.5, pl-5, pl-7.5, pl-10]
    designs: [VSC-PL, VSC-Risk-PL, VSC-Risk-offline-PL]
  - name: packet_loss_slot
    sets: [pl-slot-2.5, pl-slot-5, pl-slot-7.5, pl-slot-10]
    designs: [VSC-PL, VSC-Risk-PL, VSC-Risk-offline-PL]

# The trace figures: bus 3's frequency deviation, every design of a figure on the same
# scenario of `set` (the worst among them), or one design on the worst scenario of each of
# `worst_of` (Fig. 5). A figure whose study did not run is left out.
traces:
  - figure: fig4
    caption: "Frequency deviation of VSC-Risk against the delay-compensator designs DC-15 and
      DC-30 (h_max = 0.10 s)."
    study: delay
    set: delay-0.10
    designs: [VSC-Risk, DC-15, DC-30, VSC-Risk-offline]
  - figure: fig5
    caption: "Frequency deviation of VSC-Risk for different maximum delays."
    study: delay
    worst_of: [delay-0.02, delay-0.06, delay-0.10]
    designs: [VSC-Risk]
  - figure: fig6
    caption: "Frequency deviation of VSC and VSC-Risk."
    study: delay
    set: delay-0.10
    designs: [VSC, VSC-Risk, VSC-Risk-offline]
  - figure: fig7
    caption: "Frequency deviation of SG-Risk and VSC-Risk."
    study: delay
    set: delay-0.10
    designs: [SG-Risk, VSC-Risk, SG-Risk-offline, VSC-Risk-offline]
  - figure: fig11
    caption: "Frequency deviation of VSC-OP and VSC-Risk-OP on a perturbed operating point."
    study: operating_point
    set: op-5
    designs: [VSC-OP, VSC-Risk-OP, VSC-Risk-offline-OP]
  - figure: fig13
    caption: "Frequency deviation of VSC-PL and VSC-Risk-PL at a 5 % probability of packet
      losses."
    study: packet_loss
    set: pl-5
    designs: [VSC-PL, VSC-Risk-PL, VSC-Risk-offline-PL]

modes: [SG, SG-Risk, VSC, VSC-Risk, SG-Risk-offline, VSC-Risk-offline]  # Table III
curves: [SG, SG-Risk, VSC, VSC-Risk, SG-Risk-offline, VSC-Risk-offline]  # Fig. 3
# rc.csv: each design's R0 and Rc by `wadc evaluate`'s defaults, from its evaluation.
risk: [SG, SG-Risk, VSC, VSC-Risk, SG-Risk-offline, VSC-Risk-offline, VSC-Risk-c0.2,
       VSC-Risk-c0.4, VSC-Risk-c0.8, VSC-Risk-PL, VSC-Risk-offline-c0.2, VSC-Risk-offline-c0.4,
       VSC-Risk-offline-c0.8, VSC-Risk-offline-PL, VSC-Risk-h0.2, VSC-Risk-offline-h0.2]
dds_set: delay-0.10  # the worst scenarios of each profile's DDS designs rerun over DDS

# scenarios per set; retrain: every design trained from its scenario first (else the gains
# folder's); the worst scenarios of dds_set per design rerun in lockstep and in realtime.
profiles:
  - {name: quick, scenarios_per_set: 10, retrain: false, dds_worst_per_design: 1,
     dds_designs: [VSC-Risk]}
  - {name: paper, scenarios_per_set: 100, retrain: true, dds_worst_per_design: 5,
     dds_designs: [SG, SG-Risk, VSC, VSC-Risk]}
