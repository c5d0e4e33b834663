<?xml version="1.0" encoding="UTF-8" ?>
<!--
  Cyclone DDS for robstrided: loopback only, so the motors' topics stay on
  this computer. Use it with  export CYCLONEDDS_URI=file:///etc/robstrided/cyclonedds.xml
  (the systemd unit does) in the daemon and in every client.

  "lo" has no multicast, so discovery is unicast to well-known ports, one per
  participant index; Cyclone's default stops at index 9, i.e. 10 processes.
  MaxAutoParticipantIndex raises that to 120 (robot software easily runs more
  than 10 DDS processes).

  Sizing: each receive thread parses into a buffer of ReceiveBufferSize
  (Cyclone's default 1 MiB), touching it a page deeper only when a burst is
  still held, so a process's RSS crept up ~60 KiB a minute for a quarter of an
  hour. At 128 KiB (chunks of 32 KiB, above the 14720-byte largest message)
  a buffer is used up within a minute and replaced: the RSS stays within
  ~100 KiB. A buffer that fills is followed by another: nothing is dropped.

  Internal: no peer can make a process reassemble a sample larger than the
  largest robstrided sends (the parameters topic, 412 KiB at 128 motors), nor
  hold more than a few in reassembly per writer. robstrided applies these
  limits itself on top of any configuration (docs/safety.md).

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
    <Sizing>
      <ReceiveBufferSize>128KiB</ReceiveBufferSize>
      <ReceiveBufferChunkSize>32KiB</ReceiveBufferChunkSize>
    </Sizing>
    <Internal>
      <MaxSampleSize>512KiB</MaxSampleSize>
      <DefragReliableMaxSamples>4</DefragReliableMaxSamples>
      <DefragUnreliableMaxSamples>2</DefragUnreliableMaxSamples>
    </Internal>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>120</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1" />
      </Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
