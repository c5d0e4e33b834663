# robstrided with DDS Security on (docs/security.md): only participants with an
# identity of the keystore's CA discover it, and each may do what its role
# allows. Two simulated motors, so it runs anywhere:
#   robstridectl security init /etc/robstrided/keystore
#   robstridectl security add operator --role operator
#   robstridectl security add arm --role controller
#   robstrided --config /etc/robstrided/secure.yaml
#   robstridectl --identity operator estop --release        (works)
#   robstridectl --identity arm estop --release             (refused: role controller)
# scripts/demo --secure does all of it with a fresh keystore in build/.
dds:
  topic_prefix: rt/robstride/
  security:
    keystore: /etc/robstrided/keystore  # made by robstridectl security init; readable by the service user
    identity: robstrided                # the daemon's identity in it (role daemon)
buses:
  - name: sim_leg
    interface: sim
    bitrate: 1000000
    motors:
      - name: hip
        id: 1
        model: rs-03
        rate_hz: 500
        mode: mit
        limits: {position: [-1.5, 1.5], velocity: 6, torque: 20}
      - name: knee
        id: 2
        model: rs-02
        rate_hz: 500
        mode: position
        limits: {position: [-2.0, 0.2], velocity: 4}
