<?xml version="1.0" encoding="UTF-8" ?>
<!--
  A Fast DDS (ROS 2's default middleware) profile that meets robstrided's
  loopback-only config/cyclonedds.xml: UDP on 127.0.0.1 only, no shared
  memory or builtin transports, and 127.0.0.1 as the initial peer so that
  discovery reaches Cyclone's unicast ports at once.

    export FASTRTPS_DEFAULT_PROFILES_FILE=/etc/robstrided/fastdds-loopback.xml

  Without it, a Fast DDS node announces the host's external address, which
  Cyclone (pinned to lo) cannot reach: the two never match. To open both to
  the robot's network instead, drop this profile and set the Cyclone
  interface to the network interface (see config/cyclonedds.xml).
-->
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <transport_descriptors>
    <transport_descriptor>
      <transport_id>robstride_loopback_udp</transport_id>
      <type>UDPv4</type>
      <!-- Cyclone gives each process on the host its own unicast discovery port, by
           participant index; Fast DDS probes only the first four of an initial peer unless
           told more (with four Cyclone processes up first, discovery took 7 s, not 0.3 s). -->
      <maxInitialPeersRange>10</maxInitialPeersRange>
      <interfaceWhiteList>
        <address>127.0.0.1</address>
      </interfaceWhiteList>
    </transport_descriptor>
  </transport_descriptors>
  <participant profile_name="robstride_loopback" is_default_profile="true">
    <rtps>
      <userTransports>
        <transport_id>robstride_loopback_udp</transport_id>
      </userTransports>
      <useBuiltinTransports>false</useBuiltinTransports>
      <builtin>
        <initialPeersList>
          <locator>
            <udpv4>
              <address>127.0.0.1</address>
            </udpv4>
          </locator>
        </initialPeersList>
      </builtin>
    </rtps>
  </participant>
</profiles>
