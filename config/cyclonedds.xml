<?xml version="1.0" encoding="UTF-8" ?>
<!--
  Cyclone DDS for robstrided: loopback only, so the motors' topics stay on
  this computer. Use it with  export CYCLONEDDS_URI=file:///etc/robstrided/cyclonedds.xml
  (the systemd unit does) in the daemon and in every client.

  "lo" has no multicast, so discovery is unicast to well-known ports, one per
  participant index; Cyclone's default stops at index 9, i.e. 10 processes.
  MaxAutoParticipantIndex raises that to 120 (robot software easily runs more
  than 10 DDS processes).

  To reach the motors from other machines: replace "lo" with the robot's
  network interface (e.g. eth0), remove AllowMulticast and the Peers list,
  and set ROS_LOCALHOST_ONLY=0 on the ROS 2 side.
-->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="lo" />
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>120</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1" />
      </Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
