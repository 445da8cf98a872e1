# kind: error
# expect: an acknowledgement names the warned field and says why the warning is intended
name: m
sweep:
  seed: [0, 1]
acknowledge:
  - {field: sweep.seed, reason: ""}
