# Bad input for wadc launch: the gain of G14's exciter (area 3) uses G1's states (area 1),
# and areas 3 and 1 do not communicate in the case's WAMS graph, so no frame of area 1
# reaches area 3's agent. (gain_outside_pattern.csv is scenarios/gains/vsc.csv with that
# one entry, row 14 column 1, set to 0.01.)
case: ../../scenarios/cases/ieee68.yaml
horizon_s: 1
gain: gain_outside_pattern.csv
