<?xml version="1.0" encoding="UTF-8" ?>
<!-- vigil's Fast DDS 2.9 profile for a process set spread over several hosts (docs/hosts.md):
     shared memory between the processes of one host, UDPv4 between hosts, discovery through Fast
     DDS Discovery Servers named by ROS_DISCOVERY_SERVER (`vigil launch --discovery-server` sets it
     for its processes) or through the hosts' addresses as initial peers (`vigil launch --peers`,
     what a secure set needs), no multicast. Everything below the participant is
     the same as in vigil.xml (a test keeps the two files equal there). Every process of a set,
     on every host, must load this same file. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>vigil_shm</transport_id>
        <type>SHM</type>
        <maxInitialPeersRange>64</maxInitialPeersRange>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>vigil_udp</transport_id>
        <type>UDPv4</type>
        <!-- with --peers: every participant id of each host is tried (the default is 4) -->
        <maxInitialPeersRange>64</maxInitialPeersRange>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="vigil_participant" is_default_profile="true">
      <rtps>
        <userTransports>
          <transport_id>vigil_shm</transport_id>
          <transport_id>vigil_udp</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <discovery_config>
            <leaseDuration>
              <sec>2</sec>
            </leaseDuration>
            <leaseAnnouncement>
              <sec>0</sec>
              <nanosec>500000000</nanosec>
            </leaseAnnouncement>
          </discovery_config>
          <avoid_builtin_multicast>true</avoid_builtin_multicast>
        </builtin>
      </rtps>
    </participant>

    <!-- Lock-step and mission topics: nothing may be lost, the reader takes samples as they come.
         Writers keep their last 200 samples for late joiners (transient-local): only the logger's
         reader asks for them, so that a respawned logger records what its predecessor missed. -->
    <data_writer profile_name="vigil_writer">
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>TRANSIENT_LOCAL</kind>
        </durability>
        <data_sharing>
          <kind>OFF</kind>
        </data_sharing>
        <!-- KEEP_LAST 200 is full from the 200th write on, and Fast DDS 2.9 then puts a
             heartbeat on every sample, which every reader acknowledges: three wake-ups per
             delivery instead of one (docs/runtime.md, "Cost and scale"). -->
        <disable_heartbeat_piggyback>true</disable_heartbeat_piggyback>
      </qos>
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>200</depth>
        </historyQos>
      </topic>
      <!-- Publication stays synchronous (the default): write() hands the sample to every matched
           reader's transport before it returns, which the lock-step's loss rule relies on. The
           heartbeat period bounds how long a sample the transport dropped waits for its repair;
           100 ms, not the 3 s default (a lock-step step waits for it), nor 20 ms: a writer that
           writes every step always has a sample unacknowledged, so it sends a heartbeat every
           period to each reader, and each answers; at 51 processes 20 ms cost twice the CPU per
           step (docs/measurements.md).
           NACK suppression 100 ms, not the default 0: Fast DDS 2.9 restarts a reader's
           suppression timer with every sample it sends, and a 0 ms timer has always expired, so
           every write woke the writer's event thread (a third of a set's context switches). A
           100 ms timer is still running at the next write. It delays the repair of a lost sample
           by at most 100 ms more (a NACK for a sample sent less than 100 ms before is ignored). -->
      <times>
        <heartbeatPeriod>
          <sec>0</sec>
          <nanosec>100000000</nanosec>
        </heartbeatPeriod>
        <nackSupressionDuration>
          <sec>0</sec>
          <nanosec>100000000</nanosec>
        </nackSupressionDuration>
      </times>
    </data_writer>
    <data_reader profile_name="vigil_reader">
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
        <data_sharing>
          <kind>OFF</kind>
        </data_sharing>
      </qos>
      <topic>
        <historyQos>
          <kind>KEEP_ALL</kind>
        </historyQos>
      </topic>
      <times>
        <heartbeatResponseDelay>
          <sec>0</sec>
          <nanosec>0</nanosec>
        </heartbeatResponseDelay>
      </times>
    </data_reader>
    <!-- The logger's reader: the writers' kept samples reach a respawned logger. -->
        <data_reader profile_name="vigil_logger_reader">
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>TRANSIENT_LOCAL</kind>
        </durability>
        <data_sharing>
          <kind>OFF</kind>
        </data_sharing>
      </qos>
      <topic>
        <historyQos>
          <kind>KEEP_ALL</kind>
        </historyQos>
      </topic>
      <times>
        <heartbeatResponseDelay>
          <sec>0</sec>
          <nanosec>0</nanosec>
        </heartbeatResponseDelay>
      </times>
    </data_reader>
    <!-- An observer's reader (vigil view): best effort, so that no writer of the set ever waits
         for its acknowledgements; a set runs the same with or without one. -->
    <data_reader profile_name="vigil_observer_reader">
      <qos>
        <reliability>
          <kind>BEST_EFFORT</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
        <data_sharing>
          <kind>OFF</kind>
        </data_sharing>
      </qos>
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1000</depth>
        </historyQos>
      </topic>
    </data_reader>
    <!-- vigil/Control: the launcher tells the world of a death, the world tells members of a loss. -->
    <data_writer profile_name="vigil_control_writer">
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
        <data_sharing>
          <kind>OFF</kind>
        </data_sharing>
      </qos>
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>64</depth>
        </historyQos>
      </topic>
    </data_writer>
    <data_reader profile_name="vigil_control_reader">
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
        <data_sharing>
          <kind>OFF</kind>
        </data_sharing>
      </qos>
      <topic>
        <historyQos>
          <kind>KEEP_ALL</kind>
        </historyQos>
      </topic>
    </data_reader>

    <!-- The run's configuration: a late joiner (or a restarted process) receives it. -->
    <data_writer profile_name="vigil_config_writer">
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>TRANSIENT_LOCAL</kind>
        </durability>
        <data_sharing>
          <kind>OFF</kind>
        </data_sharing>
      </qos>
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
      </topic>
    </data_writer>
    <data_reader profile_name="vigil_config_reader">
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>TRANSIENT_LOCAL</kind>
        </durability>
        <data_sharing>
          <kind>OFF</kind>
        </data_sharing>
      </qos>
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
      </topic>
    </data_reader>
  </profiles>
</dds>
