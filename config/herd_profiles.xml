<?xml version="1.0" encoding="UTF-8" ?>
<!-- QoS and transports of every herd process (Fast DDS 2.9 profiles).
     Processes load this file themselves ($HERD_PROFILES overrides its path) and pick entities by
     profile name; no QoS is set in code.
     - participants: herd_participant (UDP only: the default, on one host and across hosts),
       herd_participant_shm (shared memory only: one host, no fault plan). One transport each:
       with Fast DDS's builtin pair (shared memory and UDP) every sample to a local peer travels
       on both, which doubles the per-sample cost of a run.
     - herd_discovery_server: the discovery server `herd run` starts for large formations; its
       address (127.0.0.1 and a free port) is set at run time and handed to the other
       participants through ROS_DISCOVERY_SERVER, Fast DDS's own variable.
     - static endpoint discovery (--discovery static): the participant profiles above with
       Fast DDS's STATIC endpoint discovery instead of SIMPLE, set in code (common/dds node.cpp)
       since the run's endpoint file (herd-static-endpoints) is known only at run time; each
       endpoint's reliability and durability in that file come from the profiles below.
     - per-tick topics (observations, commands): one set of profiles per QoS set, chosen with
       the qos option of herd run and of each process: reliable (default below 16 sheep),
       reliable_large (herd run's default from 16 sheep) and best_effort; a set may give the
       shared-memory transport writers of its own ("<set>.shm.<kind>", reliable does).
       They carry no liveliness lease: a finite lease makes every received sample restart a
       timer on the event thread. A lost agent shows as its participant leaving (lease below).
     - durable topics (scenario, run control, sheepdog status): reliable, transient-local.
     - the clock and the observers' state: best effort, newest only. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <!-- Socket buffers above Linux's 208 KiB default: at 64 sheep the world's and the
           discovery server's sockets overflowed some 3 700 times while every agent started at
           once (netstat -su, receive buffer errors), none with these. Linux caps them at
           net.core.rmem_max / wmem_max. -->
      <transport_descriptor>
        <transport_id>herd_udpv4</transport_id>
        <type>UDPv4</type>
        <sendBufferSize>1048576</sendBufferSize>
        <receiveBufferSize>4194304</receiveBufferSize>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>herd_shm</transport_id>
        <type>SHM</type>
      </transport_descriptor>
    </transport_descriptors>

    <!-- UDP only. Any message from a peer renews its lease, so the lease runs out only when a
         peer has sent nothing at all for 1.5 s: quick to notice a dead process, slow enough that
         a loaded machine does not kill healthy ones.
         mutation_tries: every process's first participant asks for the same port (participant id
         0) and Fast DDS tries the next one (+2) at most this many times, 100 by default: the
         102nd participant of a host would find no port. 1000 leaves room for 200 sheep and more
         (past about 120 participants their ports reach into the next domain's range: a run of
         200 sheep needs the next domain free). -->
    <participant profile_name="herd_participant">
      <rtps>
        <userTransports><transport_id>herd_udpv4</transport_id></userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <mutation_tries>1000</mutation_tries>
          <discovery_config>
            <leaseDuration><sec>1</sec><nanosec>500000000</nanosec></leaseDuration>
            <leaseAnnouncement><sec>0</sec><nanosec>250000000</nanosec></leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>

    <!-- Shared memory only: one host, no network rule can act on it. -->
    <participant profile_name="herd_participant_shm">
      <rtps>
        <userTransports><transport_id>herd_shm</transport_id></userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <mutation_tries>1000</mutation_tries>
          <discovery_config>
            <leaseDuration><sec>1</sec><nanosec>500000000</nanosec></leaseDuration>
            <leaseAnnouncement><sec>0</sec><nanosec>250000000</nanosec></leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>

    <!-- The discovery server of a run: clients learn from it only the participants they share a
         topic with, so a sheep hears of the world and of no other sheep. The GUID prefix is the
         one ROS_DISCOVERY_SERVER's first entry stands for (fast-discovery-server -i 0). -->
    <participant profile_name="herd_discovery_server">
      <rtps>
        <prefix>44.53.00.5f.45.50.52.4f.53.49.4d.41</prefix>
        <userTransports><transport_id>herd_udpv4</transport_id></userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <discovery_config>
            <discoveryProtocol>SERVER</discoveryProtocol>
            <leaseDuration><sec>1</sec><nanosec>500000000</nanosec></leaseDuration>
            <leaseAnnouncement><sec>0</sec><nanosec>250000000</nanosec></leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>

    <data_writer profile_name="durable_writer">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
    </data_writer>
    <data_reader profile_name="durable_reader">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
    </data_reader>

    <!-- The simulated clock (world -> supervisor, monitors): only the newest matters. -->
    <data_writer profile_name="clock_writer">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_writer>
    <data_reader profile_name="clock_reader">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_reader>

    <!-- The whole state for observers (world -> viewers): only the newest matters, and a slow
         viewer must never hold the world back. -->
    <data_writer profile_name="state_writer">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_writer>
    <data_reader profile_name="state_reader">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_reader>

    <!-- Fault notices (supervisor -> world): every one must arrive. -->
    <data_writer profile_name="notice_writer">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>32</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_writer>
    <data_reader profile_name="notice_reader">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>32</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_reader>

    <!-- QoS set "reliable": observations (world -> agent) and commands (agent -> world). A lost
         sample is repaired within one 2 ms heartbeat: the set for loss studies on small formations. -->
    <data_writer profile_name="reliable.observation_writer">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>8</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <times>
        <!-- A lost sample is repaired after one heartbeat, not the 3 s default. -->
        <heartbeatPeriod><sec>0</sec><nanosec>2000000</nanosec></heartbeatPeriod>
        <nackResponseDelay><sec>0</sec><nanosec>0</nanosec></nackResponseDelay>
      </times>
    </data_writer>
    <data_reader profile_name="reliable.observation_reader">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>8</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <times>
        <heartbeatResponseDelay><sec>0</sec><nanosec>0</nanosec></heartbeatResponseDelay>
      </times>
    </data_reader>
    <data_writer profile_name="reliable.command_writer">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>8</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <times>
        <!-- A lost sample is repaired after one heartbeat, not the 3 s default. -->
        <heartbeatPeriod><sec>0</sec><nanosec>2000000</nanosec></heartbeatPeriod>
        <nackResponseDelay><sec>0</sec><nanosec>0</nanosec></nackResponseDelay>
      </times>
    </data_writer>
    <data_reader profile_name="reliable.command_reader">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>8</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <times>
        <heartbeatResponseDelay><sec>0</sec><nanosec>0</nanosec></heartbeatResponseDelay>
      </times>
    </data_reader>

    <!-- QoS set "reliable" on shared memory: a node on the shm transport makes its per-tick
         writers from these (common/dds writer_profiles.hpp); the readers are those above. The
         same QoS but for one timer. Every sample sent to a reliable reader restarts the
         writer's NACK-suppression timer for that reader; at 0 it fires at once, so each sample
         cost the writer's event thread a wake-up. At one heartbeat period it fires at most once
         a period: a third fewer context switches per tick in open_field. A NACK that comes
         while its sample is still held back is ignored until the next heartbeat, which slows
         repairs under loss (a tenth of the samples lost: real-time factor 2.0-2.4 against
         3.4-3.9), hence shared memory only, where no fault plan acts on the wire. -->
    <data_writer profile_name="reliable.shm.observation_writer">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>8</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>2000000</nanosec></heartbeatPeriod>
        <nackResponseDelay><sec>0</sec><nanosec>0</nanosec></nackResponseDelay>
        <nackSupressionDuration><sec>0</sec><nanosec>2000000</nanosec></nackSupressionDuration>
      </times>
    </data_writer>
    <data_writer profile_name="reliable.shm.command_writer">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>8</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>2000000</nanosec></heartbeatPeriod>
        <nackResponseDelay><sec>0</sec><nanosec>0</nanosec></nackResponseDelay>
        <nackSupressionDuration><sec>0</sec><nanosec>2000000</nanosec></nackSupressionDuration>
      </times>
    </data_writer>

    <!-- QoS set "reliable_large": reliable for formations of dozens to hundreds of agents, which
         herd run picks from 16 sheep. The heartbeat of "reliable" and its per-sample timers wake
         every writer's event thread more often than a large formation ticks: at 64 sheep they
         cost 7 times the tick. Here a writer heartbeats every 100 ms, does not piggyback a
         heartbeat on each sample (which the reader would acknowledge), and holds back a repair
         for 100 ms after a send; a lost sample waits up to about 100 ms to be repaired. -->
    <data_writer profile_name="reliable_large.observation_writer">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>8</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <disable_heartbeat_piggyback>true</disable_heartbeat_piggyback>
      </qos>
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod>
        <nackResponseDelay><sec>0</sec><nanosec>0</nanosec></nackResponseDelay>
        <nackSupressionDuration><sec>0</sec><nanosec>100000000</nanosec></nackSupressionDuration>
      </times>
    </data_writer>
    <data_reader profile_name="reliable_large.observation_reader">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>8</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <times>
        <heartbeatResponseDelay><sec>0</sec><nanosec>0</nanosec></heartbeatResponseDelay>
      </times>
    </data_reader>
    <data_writer profile_name="reliable_large.command_writer">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>8</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <disable_heartbeat_piggyback>true</disable_heartbeat_piggyback>
      </qos>
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod>
        <nackResponseDelay><sec>0</sec><nanosec>0</nanosec></nackResponseDelay>
        <nackSupressionDuration><sec>0</sec><nanosec>100000000</nanosec></nackSupressionDuration>
      </times>
    </data_writer>
    <data_reader profile_name="reliable_large.command_reader">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>8</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <times>
        <heartbeatResponseDelay><sec>0</sec><nanosec>0</nanosec></heartbeatResponseDelay>
      </times>
    </data_reader>

    <!-- QoS set "best_effort": observations (world -> agent) and commands (agent -> world). -->
    <data_writer profile_name="best_effort.observation_writer">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>8</depth></historyQos></topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_writer>
    <data_reader profile_name="best_effort.observation_reader">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>8</depth></historyQos></topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_reader>
    <data_writer profile_name="best_effort.command_writer">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>8</depth></historyQos></topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_writer>
    <data_reader profile_name="best_effort.command_reader">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>8</depth></historyQos></topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_reader>
  </profiles>
</dds>
