// A deliberate violation for the layering checker's own test: the runtime including a back-end.
#pragma once

#include "sim/mujoco_backend.hpp"
