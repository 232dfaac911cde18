# Imported by `wadc import pst` from the PST data file d2a_det1.m
# in its bus numbers; per unit on the 100 MVA system base, 60 Hz.
# Kundur's two-area system (Power System Stability and Control, 1994, p. 813) as
# PST's detailed model 1 (D. Trudnowski, 1997): pdata/d2a_det1.m of GitHub cuihantao/pst
# at commit 7d252542d4615751d59c949915dd149e3da6522d (md5 2200fe77012267ef9bcec024c4bb1b21),
# shipped in tests/data/pst/; that repository has no licence file; case data are facts.
# The data have no exciters (data_exciter: none). No VSCs.
#
# mac_con: subtransient machines converted from the machine base (mva_base_data) to
# the system base; exciter: the paper's first-order exciter (eq. 1d, not in the data);
# data_exciter: exc_con (none where the data give none); a load bus's p_gen, q_gen are
# in its p_load, q_load with the opposite sign.
# Not imported (outside the case format): load_con.
# mac_con saturation S(1.0), S(1.2) not modelled (the case's machines have none): G1 G2 G3 G4.
#
# Areas by slow coherency: `wadc areas two-area.yaml --groups 2` (areas: the
# coherent groups; communication: the groups that share a tie line).
name: two-area
base_mva: 100
frequency_hz: 60

areas:
  - {id: 1, name: "coherent group 1 (reference G1)"}
  - {id: 2, name: "coherent group 2 (reference G3)"}

communication:
  - [1, 2]

buses:
  - {id: 1, area: 1, type: pv, vm: 1.03, p_gen: 7}
  - {id: 2, area: 1, type: pv, vm: 1.01, p_gen: 7}
  - {id: 3, area: 2, type: slack, vm: 1.03, p_gen: 7.185}
  - {id: 4, area: 2, type: pv, vm: 1.01, p_gen: 7}
  - {id: 5, area: 1, type: pq, vm: 1.0074}
  - {id: 6, area: 1, type: pq, vm: 0.9804}
  - {id: 7, area: 1, type: pq, vm: 0.9652, p_load: 9.67, q_load: -1}
  - {id: 8, area: 2, type: pq, vm: 0.9536}
  - {id: 9, area: 2, type: pq, vm: 0.9763, p_load: 17.67, q_load: -2.5}
  - {id: 10, area: 2, type: pq, vm: 0.9862}
  - {id: 11, area: 2, type: pq, vm: 1.0093}

branches:
  - {from: 1, to: 5, r: 0, x: 0.0167, b: 0}
  - {from: 5, to: 6, r: 0.0025, x: 0.025, b: 0.04375}
  - {from: 2, to: 6, r: 0, x: 0.0167, b: 0}
  - {from: 6, to: 7, r: 0.001, x: 0.01, b: 0.0175}
  - {from: 7, to: 8, r: 0.011, x: 0.11, b: 0.1925}
  - {from: 7, to: 8, r: 0.011, x: 0.11, b: 0.1925, circuit: 2}
  - {from: 8, to: 9, r: 0.011, x: 0.11, b: 0.1925}
  - {from: 8, to: 9, r: 0.011, x: 0.11, b: 0.1925, circuit: 2}
  - {from: 9, to: 10, r: 0.001, x: 0.01, b: 0.0175}
  - {from: 4, to: 10, r: 0, x: 0.0167, b: 0}
  - {from: 10, to: 11, r: 0.0025, x: 0.025, b: 0.04375}
  - {from: 3, to: 11, r: 0, x: 0.0167, b: 0}

generators:
  - id: G1
    bus: 1
    mva_base_data: 900
    xl: 0.022222222222222223
    ra: 0.0002777777777777778
    xd: 0.19999999999999998
    xd_prime: 0.03333333333333333
    xd_second: 0.027777777777777776
    td0_prime_s: 8
    td0_second_s: 0.03
    xq: 0.18888888888888888
    xq_prime: 0.061111111111111116
    xq_second: 0.027777777777777776
    tq0_prime_s: 0.4
    tq0_second_s: 0.05
    h_s: 58.5
    d_pu: 0
    exciter: {ka: 20, ta_s: 0.05}
    data_exciter: {type: none}
  - id: G2
    bus: 2
    mva_base_data: 900
    xl: 0.022222222222222223
    ra: 0.0002777777777777778
    xd: 0.19999999999999998
    xd_prime: 0.03333333333333333
    xd_second: 0.027777777777777776
    td0_prime_s: 8
    td0_second_s: 0.03
    xq: 0.18888888888888888
    xq_prime: 0.061111111111111116
    xq_second: 0.027777777777777776
    tq0_prime_s: 0.4
    tq0_second_s: 0.05
    h_s: 58.5
    d_pu: 0
    exciter: {ka: 20, ta_s: 0.05}
    data_exciter: {type: none}
  - id: G3
    bus: 3
    mva_base_data: 900
    xl: 0.022222222222222223
    ra: 0.0002777777777777778
    xd: 0.19999999999999998
    xd_prime: 0.03333333333333333
    xd_second: 0.027777777777777776
    td0_prime_s: 8
    td0_second_s: 0.03
    xq: 0.18888888888888888
    xq_prime: 0.061111111111111116
    xq_second: 0.027777777777777776
    tq0_prime_s: 0.4
    tq0_second_s: 0.05
    h_s: 55.575
    d_pu: 0
    exciter: {ka: 20, ta_s: 0.05}
    data_exciter: {type: none}
  - id: G4
    bus: 4
    mva_base_data: 900
    xl: 0.022222222222222223
    ra: 0.0002777777777777778
    xd: 0.19999999999999998
    xd_prime: 0.03333333333333333
    xd_second: 0.027777777777777776
    td0_prime_s: 8
    td0_second_s: 0.03
    xq: 0.18888888888888888
    xq_prime: 0.061111111111111116
    xq_second: 0.027777777777777776
    tq0_prime_s: 0.4
    tq0_second_s: 0.05
    h_s: 55.575
    d_pu: 0
    exciter: {ka: 20, ta_s: 0.05}
    data_exciter: {type: none}
