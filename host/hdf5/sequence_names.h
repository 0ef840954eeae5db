// Sequence names are keys: users and kpe's own commands look sequences up
// by name (describe --name, kpg eval's samples, a KP file beside its
// corpus), so a corpus holds each name once. HDF5 strings end at a NUL
// byte, so a name holding one would be cut and could become another's.
#pragma once

#include <span>
#include <string>

namespace kpe {

// Throws InputError "CONTEXT: sequence 'NAME' is there twice (entries I and
// J)" for the first name given twice, or "CONTEXT: the name of sequence I
// ('a\x00b') holds a NUL byte".
void check_sequence_names(const std::string& context, std::span<const std::string> names);

}  // namespace kpe
