// The Pi <-> Arduino wire protocol in one include: CRC-16, COBS framing, messages, the streaming
// decoder and the float SI conversions. docs/protocol.md describes the format.
//
// Freestanding (as src/control/servo): C++11 subset, no std::, no heap, no exceptions; compiled
// by the host (C++20) and by avr-gcc 5.4 for the firmware.
#pragma once

#include "protocol/convert.h"
#include "protocol/crc16.h"
#include "protocol/decoder.h"
#include "protocol/fixed_point.h"
#include "protocol/frame.h"
#include "protocol/messages.h"
