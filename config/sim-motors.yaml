# Simulated RobStride motors for robstride-sim (tools/robstride-sim):
#   build/bin/robstride-sim --config config/sim-motors.yaml --interface vcan0
# Every key is optional except each motor's id and model; unknown keys are errors.
name: sim0
bitrate: 1000000          # 1000000, 500000, 250000 or 125000 bit/s: sets each frame's time on the wire
seed: 1                   # seeds the wire faults below; the same seed gives the same run
tx_queue_frames: 32       # per node: frames waiting beyond this are dropped and counted
wire_faults:              # per-frame probabilities, 0..1
  drop: 0.0
  corrupt: 0.0            # flips one payload bit (a faulty adapter; real controllers catch this by CRC)
  duplicate: 0.0
  delay: 0.0
  delay_ms: 2.0
motors:
  - id: 1
    model: rs-03          # rs-00 … rs-06, el-05, cybergear
    protocol: private     # private (29-bit) or mit (11-bit, reference §A12); a type-25 switch waits for a power cycle
    mit_status_layout: flags  # MIT status bytes 6-7: flags (mode, fault, warning, 12-bit temperature) or temperature16
    bus_voltage: 48.0     # V; below 12 V the motor latches under-voltage
    quirks:               # firmware behaviours; these are the defaults
      ignore_run_mode_while_enabled: true
      ignore_zero_in_pp: true
      save_replies_with_type0: false   # false: type 2 as the manual says; true: a device-id frame
      active_report_single_shot: false
      announce_at_boot: true           # unsolicited type-0 frame after power-up
      old_firmware_feedback: false     # active reports as type 2 instead of 24
      pp_separate_deceleration: false  # PP decelerates with dcc_set instead of acc_set
      ignore_set_id: false             # true: a set-id (type 7) is dropped, the motor keeps its id
      reply_latency_us: 250
    physics:              # defaults scale with the model
      load_torque: 0.0    # N·m, a constant external load such as gravity
      # coulomb_friction: 0.05    # N·m; also inertia, viscous_damping, winding_resistance,
      #                           # thermal_resistance, thermal_capacity, ambient_temperature
      # hard_stops: [-1.5, 1.5]   # rad: the joint's travel ends there (default: a free rotor)
    wire_faults: {drop: 0.0}   # faults on the frames this motor sends (keys as above)
    faults: []            # e.g. - {at: 5.0, inject: over_temperature}
                          #      - {at: 8.0, action: silent, duration: 2.0}
                          #      - {at: 12.0, action: power_cycle}
  - id: 2
    model: rs-00
