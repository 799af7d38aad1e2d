// Shared pieces of the DDS commands (stride node, launch, topic, bench dds): the bus
// configuration of their arguments (NodeArgs, parsed in app/args.cpp) and a Ctrl-C / SIGTERM
// flag.
#pragma once

#include <atomic>
#include <string>
#include <utility>
#include <vector>

#include "app/args.hpp"
#include "bus/bus_config.hpp"

namespace stride::app {

/// The bus settings of these arguments.
bus::BusConfig node_bus_config(const NodeArgs& a);

/// Set by SIGINT/SIGTERM once install_stop_signals() ran; every wait of the DDS commands polls it.
const std::atomic<bool>& stop_requested();
void install_stop_signals();

}  // namespace stride::app
