# IEEE 68-bus, 16-machine NETS-NYPS test system in the numbering of the paper
# (generator Gi at bus i), per unit on the 100 MVA system base, 60 Hz.
# Network and machines: `wadc import pst` of the PST v3 file data16m.m (md5
# 69a7bb13044932bd1eb8e43b83bcfc4e) renumbered by bus_numbering.csv, both in tests/data/pst/
# (sources and licences in its README.md); the test
# PstImport.Data16mIsIeee68InThePapersNumbering checks it field for field. Areas, the WAMS
# graph and the VSCs are the paper's.
name: ieee68
base_mva: 100
frequency_hz: 60

areas:  # README of shared/data/ieee68: 1 = NETS, 2 = NYPS, 3-5 = equivalent areas
  - {id: 1, name: "NETS"}
  - {id: 2, name: "NYPS"}
  - {id: 3, name: "area 3 (G14)"}
  - {id: 4, name: "area 4 (G15)"}
  - {id: 5, name: "area 5 (G16)"}

# The paper's WAMS graph: area 2 exchanges data with all others, area 1 only with
# area 2, areas 3-4 and 4-5 along their ties. Undirected edges; a control node's own
# area always sees its own measurements.
communication:
  - [1, 2]
  - [2, 3]
  - [2, 4]
  - [2, 5]
  - [3, 4]
  - [4, 5]

# data16m.m `bus`: type slack/pv/pq, vm and va_deg are the load-flow set points and
# start values, p_gen at PV buses, constant-power loads p_load/q_load, shunts g/b.
# area from bus_numbering.csv.
buses:
  - {id: 1, area: 1, type: pv, vm: 1.045, p_gen: 2.5}
  - {id: 2, area: 1, type: pv, vm: 0.98, p_gen: 5.45}
  - {id: 3, area: 1, type: pv, vm: 0.983, p_gen: 6.5}
  - {id: 4, area: 1, type: pv, vm: 0.997, p_gen: 6.32}
  - {id: 5, area: 1, type: pv, vm: 1.011, p_gen: 5.052}
  - {id: 6, area: 1, type: pv, vm: 1.05, p_gen: 7}
  - {id: 7, area: 1, type: pv, vm: 1.063, p_gen: 5.6}
  - {id: 8, area: 1, type: pv, vm: 1.03, p_gen: 5.4}
  - {id: 9, area: 1, type: pv, vm: 1.025, p_gen: 8}
  - {id: 10, area: 2, type: pv, vm: 1.01, p_gen: 5}
  - {id: 11, area: 2, type: pv, vm: 1, p_gen: 10}
  - {id: 12, area: 2, type: pv, vm: 1.0156, p_gen: 13.5}
  - {id: 13, area: 2, type: slack, vm: 1.011, p_gen: 35.91}
  - {id: 14, area: 3, type: pv, vm: 1, p_gen: 17.85}
  - {id: 15, area: 4, type: pv, vm: 1, p_gen: 10}
  - {id: 16, area: 5, type: pv, vm: 1, p_gen: 40}
  - {id: 17, area: 2, type: pq, vm: 1, p_load: 60, q_load: 3}
  - {id: 18, area: 5, type: pq, vm: 1, p_load: 24.7, q_load: 1.23}
  - {id: 19, area: 1, type: pq, vm: 1}
  - {id: 20, area: 1, type: pq, vm: 1, p_load: 6.8, q_load: 1.03}
  - {id: 21, area: 1, type: pq, vm: 1, p_load: 2.74, q_load: 1.15}
  - {id: 22, area: 1, type: pq, vm: 1}
  - {id: 23, area: 1, type: pq, vm: 1, p_load: 2.48, q_load: 0.85}
  - {id: 24, area: 1, type: pq, vm: 1, p_load: 3.09, q_load: -0.92}
  - {id: 25, area: 1, type: pq, vm: 1, p_load: 2.24, q_load: 0.47}
  - {id: 26, area: 1, type: pq, vm: 1, p_load: 1.39, q_load: 0.17}
  - {id: 27, area: 1, type: pq, vm: 1, p_load: 2.81, q_load: 0.76}
  - {id: 28, area: 1, type: pq, vm: 1, p_load: 2.06, q_load: 0.28}
  - {id: 29, area: 1, type: pq, vm: 1, p_load: 2.84, q_load: 0.27}
  - {id: 30, area: 2, type: pq, vm: 1}
  - {id: 31, area: 2, type: pq, vm: 1}
  - {id: 32, area: 2, type: pq, vm: 1}
  - {id: 33, area: 2, type: pq, vm: 1, p_load: 1.12, q_load: 0}
  - {id: 34, area: 2, type: pq, vm: 1}
  - {id: 35, area: 2, type: pq, vm: 1}
  - {id: 36, area: 2, type: pq, vm: 1, p_load: 1.02, q_load: -0.1946}
  - {id: 37, area: 1, type: pq, vm: 1}
  - {id: 38, area: 2, type: pq, vm: 1}
  - {id: 39, area: 2, type: pq, vm: 1, p_load: 2.67, q_load: 0.126}
  - {id: 40, area: 2, type: pq, vm: 1, p_load: 0.6563, q_load: 0.2353}
  - {id: 41, area: 3, type: pq, vm: 1, p_load: 10, q_load: 2.5}
  - {id: 42, area: 4, type: pq, vm: 1, p_load: 11.5, q_load: 2.5}
  - {id: 43, area: 2, type: pq, vm: 1}
  - {id: 44, area: 2, type: pq, vm: 1, p_load: 2.6755, q_load: 0.0484}
  - {id: 45, area: 2, type: pq, vm: 1, p_load: 2.08, q_load: 0.21}
  - {id: 46, area: 2, type: pq, vm: 1, p_load: 1.507, q_load: 0.285}
  - {id: 47, area: 2, type: pq, vm: 1, p_load: 2.0312, q_load: 0.3259}
  - {id: 48, area: 2, type: pq, vm: 1, p_load: 2.412, q_load: 0.022}
  - {id: 49, area: 2, type: pq, vm: 1, p_load: 1.64, q_load: 0.29}
  - {id: 50, area: 2, type: pq, vm: 1, p_load: 1, q_load: -1.47}
  - {id: 51, area: 2, type: pq, vm: 1, p_load: 3.37, q_load: -1.22}
  - {id: 52, area: 1, type: pq, vm: 1, p_load: 1.58, q_load: 0.3}
  - {id: 53, area: 1, type: pq, vm: 1, p_load: 2.527, q_load: 1.1856}
  - {id: 54, area: 1, type: pq, vm: 1}
  - {id: 55, area: 1, type: pq, vm: 1, p_load: 3.22, q_load: 0.02}
  - {id: 56, area: 1, type: pq, vm: 1, p_load: 5, q_load: 1.84}
  - {id: 57, area: 1, type: pq, vm: 1}
  - {id: 58, area: 1, type: pq, vm: 1}
  - {id: 59, area: 1, type: pq, vm: 1, p_load: 2.34, q_load: 0.84}
  - {id: 60, area: 1, type: pq, vm: 1, p_load: 5.22, q_load: 1.77}
  - {id: 61, area: 1, type: pq, vm: 1, p_load: 1.04, q_load: 1.25}
  - {id: 62, area: 1, type: pq, vm: 1}
  - {id: 63, area: 1, type: pq, vm: 1}
  - {id: 64, area: 1, type: pq, vm: 1, p_load: 0.09, q_load: 0.88}
  - {id: 65, area: 1, type: pq, vm: 1}
  - {id: 66, area: 1, type: pq, vm: 1}
  - {id: 67, area: 1, type: pq, vm: 1, p_load: 3.2, q_load: 1.53}
  - {id: 68, area: 1, type: pq, vm: 1, p_load: 3.29, q_load: 0.32}

# data16m.m `line`: series r, x, total charging b; tap (off-nominal ratio, on the
# `from` side; 0 in the data means 1) and phase shift. Parallel circuits are numbered.
branches:
  - {from: 53, to: 54, r: 0.0035, x: 0.0411, b: 0.6987}
  - {from: 53, to: 30, r: 0.0008, x: 0.0074, b: 0.48}
  - {from: 54, to: 55, r: 0.0013, x: 0.0151, b: 0.2572}
  - {from: 54, to: 25, r: 0.007, x: 0.0086, b: 0.146}
  - {from: 54, to: 1, r: 0, x: 0.0181, b: 0, tap: 1.025}
  - {from: 55, to: 56, r: 0.0013, x: 0.0213, b: 0.2214}
  - {from: 55, to: 52, r: 0.0011, x: 0.0133, b: 0.2138}
  - {from: 56, to: 57, r: 0.0008, x: 0.0128, b: 0.1342}
  - {from: 56, to: 66, r: 0.0008, x: 0.0129, b: 0.1382}
  - {from: 57, to: 58, r: 0.0002, x: 0.0026, b: 0.0434}
  - {from: 57, to: 60, r: 0.0008, x: 0.0112, b: 0.1476}
  - {from: 58, to: 59, r: 0.0006, x: 0.0092, b: 0.113}
  - {from: 58, to: 63, r: 0.0007, x: 0.0082, b: 0.1389}
  - {from: 58, to: 2, r: 0, x: 0.025, b: 0, tap: 1.07}
  - {from: 59, to: 60, r: 0.0004, x: 0.0046, b: 0.078}
  - {from: 60, to: 61, r: 0.0023, x: 0.0363, b: 0.3804}
  - {from: 61, to: 30, r: 0.0019, x: 0.0183, b: 0.29}
  - {from: 62, to: 63, r: 0.0004, x: 0.0043, b: 0.0729}
  - {from: 62, to: 65, r: 0.0004, x: 0.0043, b: 0.0729}
  - {from: 62, to: 3, r: 0, x: 0.02, b: 0, tap: 1.07}
  - {from: 64, to: 63, r: 0.0016, x: 0.0435, b: 0, tap: 1.06}
  - {from: 64, to: 65, r: 0.0016, x: 0.0435, b: 0, tap: 1.06}
  - {from: 65, to: 66, r: 0.0009, x: 0.0101, b: 0.1723}
  - {from: 66, to: 67, r: 0.0018, x: 0.0217, b: 0.366}
  - {from: 67, to: 68, r: 0.0009, x: 0.0094, b: 0.171}
  - {from: 68, to: 37, r: 0.0007, x: 0.0089, b: 0.1342}
  - {from: 68, to: 19, r: 0.0016, x: 0.0195, b: 0.304}
  - {from: 68, to: 21, r: 0.0008, x: 0.0135, b: 0.2548}
  - {from: 68, to: 24, r: 0.0003, x: 0.0059, b: 0.068}
  - {from: 37, to: 52, r: 0.0007, x: 0.0082, b: 0.1319}
  - {from: 37, to: 27, r: 0.0013, x: 0.0173, b: 0.3216}
  - {from: 19, to: 20, r: 0.0007, x: 0.0138, b: 0, tap: 1.06}
  - {from: 19, to: 4, r: 0.0007, x: 0.0142, b: 0, tap: 1.07}
  - {from: 20, to: 5, r: 0.0009, x: 0.018, b: 0, tap: 1.009}
  - {from: 21, to: 22, r: 0.0008, x: 0.014, b: 0.2565}
  - {from: 22, to: 23, r: 0.0006, x: 0.0096, b: 0.1846}
  - {from: 22, to: 6, r: 0, x: 0.0143, b: 0, tap: 1.025}
  - {from: 23, to: 24, r: 0.0022, x: 0.035, b: 0.361}
  - {from: 23, to: 7, r: 0.0005, x: 0.0272, b: 0}
  - {from: 25, to: 26, r: 0.0032, x: 0.0323, b: 0.531}
  - {from: 25, to: 8, r: 0.0006, x: 0.0232, b: 0, tap: 1.025}
  - {from: 26, to: 27, r: 0.0014, x: 0.0147, b: 0.2396}
  - {from: 26, to: 28, r: 0.0043, x: 0.0474, b: 0.7802}
  - {from: 26, to: 29, r: 0.0057, x: 0.0625, b: 1.029}
  - {from: 28, to: 29, r: 0.0014, x: 0.0151, b: 0.249}
  - {from: 29, to: 9, r: 0.0008, x: 0.0156, b: 0, tap: 1.025}
  - {from: 61, to: 30, r: 0.0019, x: 0.0183, b: 0.29, circuit: 2}
  - {from: 61, to: 36, r: 0.0022, x: 0.0196, b: 0.34}
  - {from: 61, to: 36, r: 0.0022, x: 0.0196, b: 0.34, circuit: 2}
  - {from: 36, to: 17, r: 0.0005, x: 0.0045, b: 0.32}
  - {from: 34, to: 36, r: 0.0033, x: 0.0111, b: 1.45}
  - {from: 35, to: 34, r: 0.0001, x: 0.0074, b: 0, tap: 0.946}
  - {from: 33, to: 34, r: 0.0011, x: 0.0157, b: 0.202}
  - {from: 32, to: 33, r: 0.0008, x: 0.0099, b: 0.168}
  - {from: 30, to: 31, r: 0.0013, x: 0.0187, b: 0.333}
  - {from: 30, to: 32, r: 0.0024, x: 0.0288, b: 0.488}
  - {from: 53, to: 31, r: 0.0016, x: 0.0163, b: 0.25}
  - {from: 31, to: 38, r: 0.0011, x: 0.0147, b: 0.247}
  - {from: 33, to: 38, r: 0.0036, x: 0.0444, b: 0.693}
  - {from: 38, to: 46, r: 0.0022, x: 0.0284, b: 0.43}
  - {from: 46, to: 49, r: 0.0018, x: 0.0274, b: 0.27}
  - {from: 53, to: 47, r: 0.0013, x: 0.0188, b: 1.31}
  - {from: 47, to: 48, r: 0.0025, x: 0.0268, b: 0.4}
  - {from: 47, to: 48, r: 0.0025, x: 0.0268, b: 0.4, circuit: 2}
  - {from: 48, to: 40, r: 0.002, x: 0.022, b: 1.28}
  - {from: 35, to: 45, r: 0.0007, x: 0.0175, b: 1.39}
  - {from: 17, to: 43, r: 0.0005, x: 0.0276, b: 0}
  - {from: 43, to: 44, r: 0.0001, x: 0.0011, b: 0}
  - {from: 44, to: 45, r: 0.0025, x: 0.073, b: 0}
  - {from: 39, to: 44, r: 0, x: 0.0411, b: 0}
  - {from: 39, to: 45, r: 0, x: 0.0839, b: 0}
  - {from: 45, to: 51, r: 0.0004, x: 0.0105, b: 0.72}
  - {from: 50, to: 18, r: 0.0012, x: 0.0288, b: 2.06}
  - {from: 50, to: 51, r: 0.0009, x: 0.0221, b: 1.62}
  - {from: 49, to: 18, r: 0.0076, x: 0.1141, b: 1.16}
  - {from: 18, to: 42, r: 0.004, x: 0.06, b: 2.25}
  - {from: 42, to: 41, r: 0.004, x: 0.06, b: 2.25}
  - {from: 41, to: 40, r: 0.006, x: 0.084, b: 3.15}
  - {from: 31, to: 10, r: 0, x: 0.026, b: 0, tap: 1.04}
  - {from: 32, to: 11, r: 0, x: 0.013, b: 0, tap: 1.04}
  - {from: 36, to: 12, r: 0, x: 0.0075, b: 0, tap: 1.04}
  - {from: 17, to: 13, r: 0, x: 0.0033, b: 0, tap: 1.04}
  - {from: 41, to: 14, r: 0, x: 0.0015, b: 0}
  - {from: 42, to: 15, r: 0, x: 0.0015, b: 0}
  - {from: 18, to: 16, r: 0, x: 0.003, b: 0}
  - {from: 53, to: 27, r: 0.032, x: 0.32, b: 0.41}

# data16m.m `mac_con` (subtransient data), converted from the machine base (col 3) to
# the 100 MVA system base: reactances and r_a times 100/S_mach, H and D times S_mach/100.
# exciter: the paper's first-order exciter (eq. 1d) with K_a = 20, T_a = 0.05 s.
# data_exciter: data16m.m `exc_con` (the modified set PST uses): DC1 on G1-G8, a
# static exciter on G9; G10-G16 have none in the data (constant field voltage).
generators:
  - id: G1
    bus: 1
    mva_base_data: 100
    xl: 0.0125
    ra: 0
    xd: 0.1
    xd_prime: 0.031
    xd_second: 0.025
    td0_prime_s: 10.2
    td0_second_s: 0.05
    xq: 0.069
    xq_prime: 0.028
    xq_second: 0.025
    tq0_prime_s: 1.5
    tq0_second_s: 0.035
    h_s: 42
    d_pu: 0
    exciter: {ka: 20, ta_s: 0.05}
    data_exciter: {type: dc1, tr_s: 0, ka: 40, ta_s: 0.02, vr_max: 10, vr_min: -10, ke: 1, te_s: 0.785, e1: 3.9267, se1: 0.07, e2: 5.2356, se2: 0.91, kf: 0.03, tf_s: 1}
  - id: G2
    bus: 2
    mva_base_data: 100
    xl: 0.035
    ra: 0
    xd: 0.295
    xd_prime: 0.0697
    xd_second: 0.05
    td0_prime_s: 6.56
    td0_second_s: 0.05
    xq: 0.282
    xq_prime: 0.06
    xq_second: 0.05
    tq0_prime_s: 1.5
    tq0_second_s: 0.035
    h_s: 30.2
    d_pu: 0
    exciter: {ka: 20, ta_s: 0.05}
    data_exciter: {type: dc1, tr_s: 0, ka: 40, ta_s: 0.02, vr_max: 10, vr_min: -10, ke: 1, te_s: 0.785, e1: 3.9267, se1: 0.07, e2: 5.2356, se2: 0.91, kf: 0.03, tf_s: 1}
  - id: G3
    bus: 3
    mva_base_data: 100
    xl: 0.0304
    ra: 0
    xd: 0.2495
    xd_prime: 0.0531
    xd_second: 0.045
    td0_prime_s: 5.7
    td0_second_s: 0.05
    xq: 0.237
    xq_prime: 0.05
    xq_second: 0.045
    tq0_prime_s: 1.5
    tq0_second_s: 0.035
    h_s: 35.8
    d_pu: 0
    exciter: {ka: 20, ta_s: 0.05}
    data_exciter: {type: dc1, tr_s: 0, ka: 40, ta_s: 0.02, vr_max: 10, vr_min: -10, ke: 1, te_s: 0.785, e1: 3.9267, se1: 0.07, e2: 5.2356, se2: 0.91, kf: 0.03, tf_s: 1}
  - id: G4
    bus: 4
    mva_base_data: 100
    xl: 0.0295
    ra: 0
    xd: 0.262
    xd_prime: 0.0436
    xd_second: 0.035
    td0_prime_s: 5.69
    td0_second_s: 0.05
    xq: 0.258
    xq_prime: 0.04
    xq_second: 0.035
    tq0_prime_s: 1.5
    tq0_second_s: 0.035
    h_s: 28.6
    d_pu: 0
    exciter: {ka: 20, ta_s: 0.05}
    data_exciter: {type: dc1, tr_s: 0, ka: 40, ta_s: 0.02, vr_max: 10, vr_min: -10, ke: 1, te_s: 0.785, e1: 3.9267, se1: 0.07, e2: 5.2356, se2: 0.91, kf: 0.03, tf_s: 1}
  - id: G5
    bus: 5
    mva_base_data: 100
    xl: 0.027
    ra: 0
    xd: 0.33
    xd_prime: 0.066
    xd_second: 0.05
    td0_prime_s: 5.4
    td0_second_s: 0.05
    xq: 0.31
    xq_prime: 0.06
    xq_second: 0.05
    tq0_prime_s: 0.44
    tq0_second_s: 0.035
    h_s: 26
    d_pu: 0
    exciter: {ka: 20, ta_s: 0.05}
    data_exciter: {type: dc1, tr_s: 0, ka: 40, ta_s: 0.02, vr_max: 10, vr_min: -10, ke: 1, te_s: 0.785, e1: 3.9267, se1: 0.07, e2: 5.2356, se2: 0.91, kf: 0.03, tf_s: 1}
  - id: G6
    bus: 6
    mva_base_data: 100
    xl: 0.0224
    ra: 0
    xd: 0.254
    xd_prime: 0.05
    xd_second: 0.04
    td0_prime_s: 7.3
    td0_second_s: 0.05
    xq: 0.241
    xq_prime: 0.045
    xq_second: 0.04
    tq0_prime_s: 0.4
    tq0_second_s: 0.035
    h_s: 34.8
    d_pu: 0
    exciter: {ka: 20, ta_s: 0.05}
    data_exciter: {type: dc1, tr_s: 0, ka: 40, ta_s: 0.02, vr_max: 10, vr_min: -10, ke: 1, te_s: 0.785, e1: 3.9267, se1: 0.07, e2: 5.2356, se2: 0.91, kf: 0.03, tf_s: 1}
  - id: G7
    bus: 7
    mva_base_data: 100
    xl: 0.0322
    ra: 0
    xd: 0.295
    xd_prime: 0.049
    xd_second: 0.04
    td0_prime_s: 5.66
    td0_second_s: 0.05
    xq: 0.292
    xq_prime: 0.045
    xq_second: 0.04
    tq0_prime_s: 1.5
    tq0_second_s: 0.035
    h_s: 26.4
    d_pu: 0
    exciter: {ka: 20, ta_s: 0.05}
    data_exciter: {type: dc1, tr_s: 0, ka: 40, ta_s: 0.02, vr_max: 10, vr_min: -10, ke: 1, te_s: 0.785, e1: 3.9267, se1: 0.07, e2: 5.2356, se2: 0.91, kf: 0.03, tf_s: 1}
  - id: G8
    bus: 8
    mva_base_data: 100
    xl: 0.028
    ra: 0
    xd: 0.29
    xd_prime: 0.057
    xd_second: 0.045
    td0_prime_s: 6.7
    td0_second_s: 0.05
    xq: 0.28
    xq_prime: 0.05
    xq_second: 0.045
    tq0_prime_s: 0.41
    tq0_second_s: 0.035
    h_s: 24.3
    d_pu: 0
    exciter: {ka: 20, ta_s: 0.05}
    data_exciter: {type: dc1, tr_s: 0, ka: 40, ta_s: 0.02, vr_max: 10, vr_min: -10, ke: 1, te_s: 0.785, e1: 3.9267, se1: 0.07, e2: 5.2356, se2: 0.91, kf: 0.03, tf_s: 1}
  - id: G9
    bus: 9
    mva_base_data: 100
    xl: 0.0298
    ra: 0
    xd: 0.2106
    xd_prime: 0.057
    xd_second: 0.045
    td0_prime_s: 4.79
    td0_second_s: 0.05
    xq: 0.205
    xq_prime: 0.05
    xq_second: 0.045
    tq0_prime_s: 1.96
    tq0_second_s: 0.035
    h_s: 34.5
    d_pu: 0
    exciter: {ka: 20, ta_s: 0.05}
    data_exciter: {type: static, tr_s: 0.01, ka: 200, vr_max: 5, vr_min: -5}
  - id: G10
    bus: 10
    mva_base_data: 100
    xl: 0.0199
    ra: 0
    xd: 0.169
    xd_prime: 0.0457
    xd_second: 0.04
    td0_prime_s: 9.37
    td0_second_s: 0.05
    xq: 0.115
    xq_prime: 0.045
    xq_second: 0.04
    tq0_prime_s: 1.5
    tq0_second_s: 0.035
    h_s: 31
    d_pu: 0
    exciter: {ka: 20, ta_s: 0.05}
    data_exciter: {type: none}
  - id: G11
    bus: 11
    mva_base_data: 100
    xl: 0.0103
    ra: 0
    xd: 0.128
    xd_prime: 0.018
    xd_second: 0.012
    td0_prime_s: 4.1
    td0_second_s: 0.05
    xq: 0.123
    xq_prime: 0.015
    xq_second: 0.012
    tq0_prime_s: 1.5
    tq0_second_s: 0.035
    h_s: 28.2
    d_pu: 0
    exciter: {ka: 20, ta_s: 0.05}
    data_exciter: {type: none}
  - id: G12
    bus: 12
    mva_base_data: 100
    xl: 0.022
    ra: 0
    xd: 0.101
    xd_prime: 0.031
    xd_second: 0.025
    td0_prime_s: 7.4
    td0_second_s: 0.05
    xq: 0.095
    xq_prime: 0.028
    xq_second: 0.025
    tq0_prime_s: 1.5
    tq0_second_s: 0.035
    h_s: 92.3
    d_pu: 0
    exciter: {ka: 20, ta_s: 0.05}
    data_exciter: {type: none}
  - id: G13
    bus: 13
    mva_base_data: 200
    xl: 0.0015
    ra: 0
    xd: 0.0148
    xd_prime: 0.00275
    xd_second: 0.002
    td0_prime_s: 5.9
    td0_second_s: 0.05
    xq: 0.0143
    xq_prime: 0.0025
    xq_second: 0.002
    tq0_prime_s: 1.5
    tq0_second_s: 0.035
    h_s: 496
    d_pu: 0
    exciter: {ka: 20, ta_s: 0.05}
    data_exciter: {type: none}
  - id: G14
    bus: 14
    mva_base_data: 100
    xl: 0.0017
    ra: 0
    xd: 0.018
    xd_prime: 0.00285
    xd_second: 0.0023
    td0_prime_s: 4.1
    td0_second_s: 0.05
    xq: 0.0173
    xq_prime: 0.0025
    xq_second: 0.0023
    tq0_prime_s: 1.5
    tq0_second_s: 0.035
    h_s: 300
    d_pu: 0
    exciter: {ka: 20, ta_s: 0.05}
    data_exciter: {type: none}
  - id: G15
    bus: 15
    mva_base_data: 100
    xl: 0.0017
    ra: 0
    xd: 0.018
    xd_prime: 0.00285
    xd_second: 0.0023
    td0_prime_s: 4.1
    td0_second_s: 0.05
    xq: 0.0173
    xq_prime: 0.0025
    xq_second: 0.0023
    tq0_prime_s: 1.5
    tq0_second_s: 0.035
    h_s: 300
    d_pu: 0
    exciter: {ka: 20, ta_s: 0.05}
    data_exciter: {type: none}
  - id: G16
    bus: 16
    mva_base_data: 200
    xl: 0.00205
    ra: 0
    xd: 0.0178
    xd_prime: 0.00355
    xd_second: 0.00275
    td0_prime_s: 7.8
    td0_second_s: 0.05
    xq: 0.0167
    xq_prime: 0.003
    xq_second: 0.00275
    tq0_prime_s: 1.5
    tq0_second_s: 0.035
    h_s: 450
    d_pu: 0
    exciter: {ka: 20, ta_s: 0.05}
    data_exciter: {type: none}

# Added for the paper (section V-A): three VSCs as constant-power injections in the
# power flow (G13, the slack, balances); in the dynamics their active power is an
# input around p0 (dQ = 0). Ratings in pu on 100 MVA.
vscs:
  - {id: V1, bus: 20, p0: 1.0, q0: 0.0, rating: 2.0}
  - {id: V2, bus: 42, p0: 1.0, q0: 0.0, rating: 2.0}
  - {id: V3, bus: 54, p0: 1.0, q0: 0.0, rating: 2.0}
