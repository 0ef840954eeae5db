#include "host/vulkan/host_access.h"

#include <string>

#include "host/vulkan/result.h"

namespace kpe::vk {

void check_host_access(const Buffer& buffer, size_t bytes, const char* verb) {
  if (bytes > buffer.size())
    fail(std::string(verb) + " of " + format_bytes(bytes) + " overruns a " + format_bytes(buffer.size()) + " " +
         buffer_kind_name(buffer.kind()));
}

}  // namespace kpe::vk
