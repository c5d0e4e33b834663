# robstrided reference configuration: every key, its default and its meaning.
# Unknown keys are errors, so a typo never passes silently. Check a file with
#   robstrided --config FILE --check
# which validates it and prints each bus's budget.

dds:
  domain: 0                  # DDS domain id, 0..232
  topic_prefix: rt/robstride/  # topics are PREFIX + state, command, …; ROS 2 sees /robstride/...
                             # (several daemons in one domain need different prefixes)
  state_rate_hz: 0           # at most this many state samples per bus per second (each when a cycle's
                             # replies are in); 0 = the fastest motor's rate. A spread bus completes a
                             # cycle per motor slot: for each reply's state at once, motors x rate
                             # (or schedule: grouped, one cycle per tick)
  diagnostics_rate_hz: 1     # per-bus and per-motor statistics on PREFIX + diagnostics
  # security:                # DDS Security (docs/security.md); off without this section
  #   enabled: true          # false keeps the section but turns it off
  #   keystore: /etc/robstrided/keystore  # absolute; made by robstridectl security init
  #   identity: robstrided   # the daemon's identity in it (role daemon); domain must then be 0..230

realtime:                    # opt-in; without the privileges the daemon warns and runs on
  priority: 0                # SCHED_FIFO priority 1..99 for the bus threads; 0 = normal scheduling
  cpus: []                   # CPUs the bus threads may run on, e.g. [2, 3]
  lock_memory: false         # mlockall: no page faults on the real-time path

buses:                       # one real-time thread per bus
  - name: left_leg           # a-z, 0-9, _: names DDS fields; unique
    interface: can0          # a SocketCAN interface, "sim" for an in-process simulated bus, or
                             # serial:/dev/serial/by-id/… for RobStride's USB-CAN adapter
    # baud: 921600           # serial:PATH only: the adapter's tty speed
    bitrate: 1000000         # 1000000 (default), 500000, 250000 or 125000; must match the motors
    host_id: 0xFD            # the id this daemon uses as host (bits 15..8 of requests); default 0xFD
    max_load: 0.8            # refuse schedules above this fraction of the bitrate; the rest is for admin frames
    schedule: spread         # spread (default): each motor at its own phase, a wake-up for its frame and its
                             # reply, the bus evenly loaded; grouped: every motor due in a tick back to back,
                             # their replies taken together, about two wake-ups a tick (less CPU with many
                             # motors; a burst on the wire, later replies for the last)
    # sim:                   # interface: sim only
    #   seed: 1              # wire-fault generator seed
    #   tx_queue_frames: 32
    #   wire_faults: {drop: 0.0, corrupt: 0.0, duplicate: 0.0, delay: 0.0, delay_ms: 2}
    motors:
      - name: hip_pitch      # unique across all buses; clients address motors by name
        id: 1                # CAN id 1..127 (factory default 127); unique on the bus
        model: rs-03         # rs-00 … rs-06, el-05, cybergear: sets the scaling ranges
        # protocol: private  # or mit: a motor switched to the MIT protocol (11-bit frames); no current mode there
        # ranges: {position: 12.57, velocity: 20, torque: 60, kp: 5000, kd: 100, current: 43}
        #                    # override the model's manual ranges (old firmware, other tables)
        rate_hz: 500         # command/feedback frames per second, 1..2000; default 100
        trigger: clock       # clock (default): a frame every 1/rate_hz, with the newest setpoint;
                             # setpoint: a fresh setpoint goes out at once (one frame of latency, for a
                             # controller with its own loop), at most rate_hz, which the budget counts
        # min_rate_hz: 20    # trigger setpoint only: the clock's poll rate while no setpoints come (feedback,
                             # watchdogs); default max(20, 2000 / command_timeout_ms), at most rate_hz
        mode: mit            # mode at start: mit, position (CSP), velocity, current, damp, hold; default mit
        limits:              # every setpoint is clamped into these (reported); defaults: the model's ranges
          position: [-1.5, 1.5]  # rad
          velocity: 10       # rad/s, ±
          torque: 30         # N·m, ±
          current: 20        # A, ±
          kp: 200
          kd: 5
        command_timeout_ms: 100   # no fresh setpoint for this long → on_timeout; ≥ two periods, ≤ 5000; default 100
        on_timeout: damp     # damp (kp = 0, kd = damp_kd), hold (hold the measured position), disable (stop)
        latch_timeout: false # true: after a timeout wait for an explicit clear, not just a new setpoint
        damp_kd: 1.0         # kd used by damp; ≤ limits.kd; default 1.0 (or limits.kd if lower)
        motor_can_timeout_ms: 200 # written to the motor's canTimeout (0x7028) at start and on every enable,
                             # read back while enabled: the motor stops by itself when the daemon goes
                             # quiet; ≥ three periods, ≤ 10000; 0 = off, only with allow_no_motor_watchdog
        allow_no_motor_watchdog: false # true: motor_can_timeout_ms may be 0 (a dead daemon leaves the motor running)
        on_position_limit: hold   # measured position past a limit by more than the margin: hold (the nearest
                             # limit, with the hold gains), damp, or disable (the joint coasts: only with a
                             # brake or enough friction, docs/safety.md); past the limit itself every MIT
                             # frame pulls back with at least the hold gains
        position_limit_margin: 0.1  # rad, 0..1
        # position_limit_approach: 0.1  # rad inside a limit (or two clock periods away at the measured
                             # velocity) where nothing pushes outward and MIT brakes with hold.kd; default
                             # position_limit_margin, 0..1
        # hold: {kp: 100, kd: 5}  # the gains of every hold the daemon commands (timeout, position limit,
                             # hold setpoints); never a client's; default 2 % of the model's kp range and
                             # 10 % of its kd range, capped by limits.kp/kd; kp 0 is refused
        store_min_interval_ms: 1000 # flash-wear guard: at most one store (param set --store, save, zero --store)
        stores_per_hour: 60  #   per interval, and this many an hour; more are answered busy with when
                             #   the next may go
        params:              # written at start and read back; drift from these is reported
          loc_kp: 60         # tuning and zero-frame parameters (docs/safety.md); limit parameters only up to
                             # the limits; never run_mode, canTimeout or the setpoint refs. param set refuses
                             # what is set here
        enable_on_start: false    # default false: motors are enabled only on request
        # sim:               # interface: sim only: the simulated motor behind this one
        #   bus_voltage: 48
        #   quirks: {ignore_run_mode_while_enabled: true, save_replies_with_type0: false}
        #   physics: {load_torque: 0.0}
        #   wire_faults: {drop: 0.0}
        #   faults: [{at: 5.0, inject: over_temperature}]
