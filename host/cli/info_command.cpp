// kpe info: what a corpus or KP file holds, or the Vulkan devices.
#include <cstdio>
#include <memory>

#include "engine/base/error.h"
#include "engine/base/shown_text.h"
#include "host/cli/commands.h"
#include "host/hdf5/file_info.h"
#include "host/hdf5/name_listing.h"
#include "host/vulkan/device_select.h"

namespace kpe::cli {

void add_info_command(CLI::App& app) {
  auto path = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  auto devices = std::make_shared<bool>(false);
  auto names = std::make_shared<bool>(false);
  CLI::App* sub = app.add_subcommand("info", "Describe a corpus or KP file, or list Vulkan devices");
  sub->add_option("file", *path, "corpus or KP .h5 file");
  CLI::Option* json_flag = sub->add_flag("--json", *json, "machine-readable output");
  CLI::Option* devices_flag = sub->add_flag("--devices", *devices, "list Vulkan devices and their limits");
  sub->add_flag("--names", *names,
                "list the file's sequence names, one a line (escaped as in error lines), for describe --name")
      ->excludes(json_flag)
      ->excludes(devices_flag);
  sub->callback([path, json, devices, names] {
    if (*devices) {
      std::fputs(vk::format_device_list(vk::list_devices()).c_str(), stdout);
      return;
    }
    if (path->empty()) throw Error("info: give a FILE.h5 or --devices");
    if (*names) {
      // Written as they are read: a file may hold millions.
      for_each_sequence_name(*path, [](const std::string& name) { std::fputs((one_line(name) + "\n").c_str(), stdout); });
      return;
    }
    std::fputs((*json ? describe_h5(*path).dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n" : describe_h5_text(*path)).c_str(), stdout);
  });
}

}  // namespace kpe::cli
