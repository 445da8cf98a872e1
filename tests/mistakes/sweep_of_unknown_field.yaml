# kind: error
# expect: field `sweep.fields.vehicle.tyre_stiffness[0]`: variant `tyre_stiffness=150000`: in `vehicle`: unknown field `tyre_stiffness`
name: m
sweep:
  fields:
    vehicle.tyre_stiffness: [150000, 170000]

