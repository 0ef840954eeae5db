// kpe.devices: where extraction and decoding can run.
#include "engine/base/error.h"
#include "host/python/bindings.h"
#include "host/vulkan/device_select.h"

namespace kpe::python {
namespace {

py::list devices() {
  py::list out;
  py::dict cpu;
  cpu["device"] = "cpu";
  cpu["name"] = "cpu";
  cpu["type"] = "cpu";
  out.append(cpu);
  std::vector<vk::DeviceInfo> list;
  try {
    list = vk::list_devices();
  } catch (const Error&) {
    return out;  // no Vulkan loader or driver: the CPU alone
  }
  for (const vk::DeviceInfo& d : list) {
    if (!d.usable()) continue;
    py::dict v;
    v["device"] = "vulkan:" + std::to_string(d.index);
    v["name"] = d.name;
    v["type"] = vk::device_type_name(d.type);
    v["driver"] = d.driver;
    out.append(v);
  }
  return out;
}

}  // namespace

void bind_devices(py::module_& m) {
  m.def("devices", &devices, R"doc(The devices to pass as device=: a dict per device, {"device"
("cpu", "vulkan:N"), "name", "type" (cpu, discrete, integrated, virtual),
"driver" (Vulkan)}; Vulkan devices that cannot run kpe are left out.)doc");
}

}  // namespace kpe::python
