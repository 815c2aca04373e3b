#pragma once
/// \file
/// Runtime samples (sim::Envelope) <-> recording records (pb::Record), both ways, lossless: how a
/// sample is stored in a `.vrec` (services/io/recording.h). It lives in services/io, next to the
/// file format it defines, so that the recording writer needs nothing from services/convert.

#include "recording.pb.h"
#include "sim/envelope.h"

namespace vigil::io {

pb::Record ToRecord(const sim::Envelope& e);
/// False when the record holds no sample (the `end` record, or an unknown payload).
bool FromRecord(const pb::Record& r, sim::Envelope* e);
/// The record without its wall-clock stamps: what two runs of one scenario, seed and fault
/// schedule agree on, whatever the transport (`vigil record diff`, `vigil chaos`).
pb::Record Deterministic(pb::Record r);

}  // namespace vigil::io
