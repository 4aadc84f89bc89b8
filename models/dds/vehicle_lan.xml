<?xml version="1.0" encoding="UTF-8"?>
<!--
  dockplan on a vehicle / docking-station LAN: an example Fast DDS 2.9 profile.

  Use:  dockplan serve --dds-profile models/dds/vehicle_lan.xml [--dds-profile-name dockplan_participant]
        dockplan plan  --dds-profile models/dds/vehicle_lan.xml --heading 180

  Without --dds-profile every dockplan participant stays on this host (shared memory + UDPv4 on
  127.0.0.1). This profile instead talks to named peers on one wired network, and still never
  uses multicast, so it works on switches that drop or rate-limit it and never floods the
  vehicle's acoustic/radio bridges. Edit the three marked values for your network.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <!-- Same-host peers (the planner and the arm bridge on the DS computer) use shared memory. -->
      <transport_descriptor>
        <transport_id>dockplan_shm</transport_id>
        <type>SHM</type>
        <!-- Room for several of the largest samples (plan replies are a few kB). -->
        <segment_size>4194304</segment_size>
      </transport_descriptor>
      <!-- Other hosts: UDPv4 bound to the LAN interface only (Fast DDS 2.9 takes addresses, not
           interface names). EDIT: this computer's address on the DS/vehicle LAN. -->
      <transport_descriptor>
        <transport_id>dockplan_lan_udp</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList>
          <address>192.168.10.2</address>
        </interfaceWhiteList>
        <!-- Samples stay far below the 64 kB UDP datagram limit; larger ones would fragment. -->
        <maxMessageSize>65000</maxMessageSize>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="dockplan_participant" is_default_profile="true">
      <rtps>
        <name>dockplan</name>
        <!-- Only the transports above: the builtin ones announce over multicast everywhere. -->
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>dockplan_shm</transport_id>
          <transport_id>dockplan_lan_udp</transport_id>
        </userTransports>
        <builtin>
          <discovery_config>
            <!-- A peer that vanished (power cut, cable) is dropped after 3 s, not the default 20 s,
                 so clients notice a lost planner quickly. -->
            <leaseDuration>
              <sec>3</sec>
            </leaseDuration>
            <leaseAnnouncement>
              <sec>1</sec>
            </leaseAnnouncement>
          </discovery_config>
          <avoid_builtin_multicast>true</avoid_builtin_multicast>
          <!-- Unicast discovery: every host that runs dockplan participants. EDIT: the list.
               Without a port, Fast DDS tries the first few participant ids of the domain. -->
          <initialPeersList>
            <locator>
              <udpv4>
                <address>192.168.10.2</address>  <!-- this computer (the DS planner) -->
              </udpv4>
            </locator>
            <locator>
              <udpv4>
                <address>192.168.10.20</address>  <!-- EDIT: the vehicle's / operator's computer -->
              </udpv4>
            </locator>
          </initialPeersList>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
