# Bad input for wadc launch: a lockstep mode that is neither strict nor deadline.
case: ../../scenarios/cases/ieee68.yaml
horizon_s: 1
launch: {mode: lockstep, lockstep: loose}
