# The demo's configuration: one in-process simulated bus with four motors of
# mixed models. Nothing here touches CAN hardware.
#   build/bin/robstrided --config config/sim.yaml
dds:
  topic_prefix: rt/robstride/
buses:
  - name: sim_arm
    interface: sim
    bitrate: 1000000
    sim:
      seed: 1
    motors:
      - name: shoulder
        id: 1
        model: rs-03
        rate_hz: 500
        mode: mit
        limits: {position: [-2.0, 2.0], velocity: 8, torque: 30}
      - name: elbow
        id: 2
        model: rs-02
        rate_hz: 500
        mode: position
        limits: {position: [-2.5, 2.5], velocity: 6}
      - name: wrist
        id: 3
        model: rs-00
        rate_hz: 250
        mode: velocity
      - name: gripper
        id: 4
        model: el-05
        rate_hz: 100
        mode: current
        limits: {current: 5}
        sim:
          # A gripper's jaw: its load pushes it to the end of its travel, where it rests.
          physics: {load_torque: 0.2, coulomb_friction: 0.1, hard_stops: [-0.2, 1.2]}
