# DDS settings of stride's nodes and tools (stride node, stride launch, stride topic, stride bench
# dds). See docs/ros2.md. Override a key with --set bus.<key>=<value>.
bus:
  # DDS domain. Precedence: --set bus.domain_id=N, then the ROS_DOMAIN_ID environment variable,
  # then this value.
  domain_id: 0
  # loopback_shm: UDP bound to 127.0.0.1 plus shared memory (default; a ROS 2 node started with
  #               ROS_LOCALHOST_ONLY=1 on this host sees stride's topics)
  # loopback:     UDP bound to 127.0.0.1 only
  # shm:          shared memory only (same host, peers must enable shared memory)
  # udp:          UDP on the addresses in udp_interfaces (a real network: explicit opt-in)
  transport: loopback_shm
  udp_interfaces: []
  # Unicast discovery peers ("address" or "address:port"). An address alone means the first
  # max_peer_participants participants at that address (ports 7410 + 250 * domain + 2 * i).
  # Needs no multicast, so discovery also works on a host with no network at all.
  initial_peers: [127.0.0.1]
  max_peer_participants: 10
  # Period of the participant announcements (Fast-DDS default 3 s). A participant that missed the
  # first burst of announcements is found at the next one: shorter is faster to (re)discover.
  announcement_period_s: 1.0
  # Give up when the peer's readers/writers have not matched within this time.
  discovery_timeout_s: 15
  # Controller node: longest wait for the next observation before it gives up.
  observation_timeout_s: 2.0
  # Sim node: longest wait for the command of a cycle; then motors to damping and the run ends.
  command_timeout_s: 2.0
  # History depth of the sensor-data topics (ROS 2 sensor-data profile: best effort, keep last 5).
  sensor_depth: 5
  # History depth of the reliable lockstep topics (observation, joint command, walking state).
  lockstep_depth: 10
