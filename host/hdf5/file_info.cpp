#include "host/hdf5/file_info.h"

#include <algorithm>
#include <filesystem>
#include <iomanip>
#include <sstream>

#include "engine/base/error.h"
#include "engine/base/format_bytes.h"
#include "engine/base/shown_text.h"
#include "host/hdf5/contained_call.h"
#include "host/hdf5/corpus_file.h"
#include "host/hdf5/h5.h"
#include "host/hdf5/hdf5_input.h"
#include "host/hdf5/kp_file.h"

namespace kpe {
namespace {

using nlohmann::json;

json numeric_attribute(hid_t attribute, hid_t type, hssize_t count) {
  const bool integer = H5Tget_class(type) == H5T_INTEGER;
  std::vector<int64_t> ints(integer ? count : 0);
  std::vector<double> reals(integer ? 0 : count);
  if (integer ? H5Aread(attribute, H5T_NATIVE_INT64, ints.data()) < 0
              : H5Aread(attribute, H5T_NATIVE_DOUBLE, reals.data()) < 0)
    return "(unreadable: " + hdf5_error_detail() + ")";
  const json values = integer ? json(ints) : json(reals);
  return count == 1 ? values[0] : values;
}

// A string, a number or a list of numbers; other types by their description.
json attribute_value(hid_t obj, const std::string& name, const std::string& context, Hdf5Inventory& inventory) {
  const H5Handle attribute(H5Aopen(obj, name.c_str(), H5P_DEFAULT));
  const H5Handle type(H5Aget_type(attribute.get()));
  const H5Handle space(H5Aget_space(attribute.get()));
  const hssize_t count = H5Sget_simple_extent_npoints(space.get());
  const H5T_class_t cls = H5Tget_class(type.get());
  if (cls == H5T_STRING && count == 1) return read_string_attribute(obj, name, context, &inventory);
  if ((cls == H5T_INTEGER || cls == H5T_FLOAT) && count > 0)
    return numeric_attribute(attribute.get(), type.get(), count);
  return type_description(type.get());
}

json attributes_of(hid_t obj, const std::string& context, Hdf5Inventory& inventory) {
  const std::vector<std::string> names = attribute_names(obj);
  json out = json::object();
  for (const std::string& name : names) out[name] = attribute_value(obj, name, context, inventory);
  return out;
}

std::string layout_name(hid_t dcpl) {
  switch (H5Pget_layout(dcpl)) {
    case H5D_COMPACT: return "compact";
    case H5D_CONTIGUOUS: return "contiguous";
    case H5D_CHUNKED: return "chunked";
    case H5D_VIRTUAL: return "virtual";
    default: return "unknown";
  }
}

json dataset_entry(hid_t dataset, const std::string& name) {
  const H5Handle type(H5Dget_type(dataset));
  const H5Handle dcpl(H5Dget_create_plist(dataset));
  const std::vector<hsize_t> shape = dataset_shape(dataset);
  json entry = {{"name", "/" + name},
                {"type", type_description(type.get())},
                {"shape", shape},
                {"layout", layout_name(dcpl.get())},
                {"stored_bytes", H5Dget_storage_size(dataset)}};
  if (H5Pget_layout(dcpl.get()) == H5D_CHUNKED) {
    std::vector<hsize_t> chunk(shape.size());
    H5Pget_chunk(dcpl.get(), static_cast<int>(chunk.size()), chunk.data());
    entry["chunks"] = chunk;
    entry["filters"] = dataset_filters(dataset);
  }
  const H5T_class_t cls = H5Tget_class(type.get());
  if (cls == H5T_INTEGER || cls == H5T_FLOAT) {
    hsize_t values = 1;
    for (hsize_t d : shape) values *= d;
    entry["raw_bytes"] = values * H5Tget_size(type.get());
  }
  return entry;
}

json datasets_of(hid_t file) {
  const std::vector<std::string> names = member_names(file);
  json out = json::array();
  for (const std::string& name : names) {
    const H5Handle object(H5Oopen(file, name.c_str(), H5P_DEFAULT));
    if (object.valid() && H5Iget_type(object.get()) == H5I_DATASET)
      out.push_back(dataset_entry(object.get(), name));
  }
  return out;
}

json corpus_summary(const std::string& path) {
  const CorpusReader corpus = CorpusReader::open(path);
  const SourceFormat& f = corpus.format();
  json summary = {{"sequences", corpus.sequences()},
                  {"source_frames", corpus.source_frames()},
                  {"kp_frames", corpus.kp_frames(0, corpus.sequences())},
                  {"skeleton", corpus.skeleton().name},
                  {"joints_per_frame", corpus.num_joints()},
                  {"fps", f.fps},
                  {"up_axis", f.up == UpAxis::y ? "y" : "z"},
                  {"metres_per_unit", f.metres_per_unit},
                  {"texts", !corpus.texts().empty()}};
  // With /fps the root rate is only a default: show the range the
  // sequences actually have.
  if (const std::vector<double>& rates = corpus.sequence_fps(); !rates.empty()) {
    const auto [lowest, highest] = std::minmax_element(rates.begin(), rates.end());
    summary["sequence_fps"] = {{"min", *lowest}, {"max", *highest}};
  }
  return summary;
}

json kp_summary(const std::string& path) {
  const KpReader kp = KpReader::open(path);
  const KpFileHeader& h = kp.header();
  return {{"sequences", kp.sequences()},
          {"frames", kp.frames()},
          {"fps", kp.fps()},
          {"phrases", kp.width()},
          {"available_phrases", std::count(h.available.begin(), h.available.end(), 1)},
          {"indicators", h.with_indicators},
          {"compression", kp_compression_id(h.compression)},
          {"profile", h.profile},
          {"threshold", h.threshold},
          {"device", h.device},
          {"engine_version", h.engine_version},
          {"skeleton", h.skeleton},
          {"source", h.source}};
}

// File content in the text form: strings escaped as in error lines (a name
// or attribute may hold an escape sequence or a newline), other values as
// JSON, which escapes controls and replaces bytes that are not UTF-8.
std::string value_text(const json& v) {
  return v.is_string() ? one_line(v.get<std::string>()) : v.dump(-1, ' ', false, json::error_handler_t::replace);
}

std::string summary_text(const json& d) {
  if (d.contains("problem")) return "  problem: " + d["problem"].get<std::string>() + "\n";
  if (!d.contains("summary")) return "";
  const json& s = d["summary"];
  std::ostringstream out;
  if (d["kind"] == "corpus") {
    out << "  " << s["sequences"] << " sequences, " << s["source_frames"] << " frames at ";
    if (s.contains("sequence_fps"))
      out << s["sequence_fps"]["min"] << ".." << s["sequence_fps"]["max"] << " fps per sequence";
    else
      out << s["fps"] << " fps";
    out << " (" << s["kp_frames"] << " at 30 fps), skeleton "
        << value_text(s["skeleton"]) << " (" << s["joints_per_frame"] << " joints), up axis "
        << value_text(s["up_axis"]) << ", " << s["metres_per_unit"] << " m per unit, texts "
        << (s["texts"].get<bool>() ? "yes" : "no") << "\n";
  } else {
    out << "  " << s["sequences"] << " sequences, " << s["frames"] << " frames at " << s["fps"]
        << " fps, " << s["phrases"] << " phrases (" << s["available_phrases"] << " available)\n"
        << "  profile " << value_text(s["profile"]) << ", threshold " << s["threshold"]
        << ", device " << value_text(s["device"]) << ", engine " << value_text(s["engine_version"])
        << "\n  source " << value_text(s["source"]) << " (skeleton " << value_text(s["skeleton"])
        << "), indicators " << (s["indicators"].get<bool>() ? "yes" : "no") << ", compression "
        << value_text(s["compression"]) << "\n";
  }
  return out.str();
}

std::string dataset_text(const json& e) {
  std::ostringstream out;
  out << "  " << std::left << std::setw(13) << value_text(e["name"]) << ' ' << std::setw(24)
      << value_text(e["type"]) << ' ' << e["shape"].dump() << ", " << value_text(e["layout"]);
  if (e.contains("chunks")) out << ' ' << e["chunks"].dump();
  if (e.contains("filters") && !e["filters"].empty()) {
    out << ',';
    for (const json& f : e["filters"]) out << ' ' << value_text(f);
  }
  out << ", stored " << format_bytes(e["stored_bytes"].get<uint64_t>());
  if (e.contains("raw_bytes")) out << " of " << format_bytes(e["raw_bytes"].get<uint64_t>());
  return out.str() + "\n";
}

}  // namespace

json describe_h5(const std::string& path) {
  json d;
  {
    Hdf5Lock lock;
    Hdf5Input input = open_hdf5_file(path);
    const H5Handle& file = input.file;
    d["path"] = path;
    d["file_bytes"] = std::filesystem::file_size(path);
    // The listing walks every dataset and attribute of a file info may be
    // shown because it is damaged; a heap the probe passed can still crash
    // the library on another walk (H5Aiterate2 on a byte-flipped corpus
    // that extract reads), so it runs contained and comes back as JSON.
    const std::string listing = run_contained(path, "its datasets and attributes", {}, [&](int out_fd) {
      json l;
      l["datasets"] = datasets_of(file.get());
      l["attributes"] = attributes_of(file.get(), path, input.inventory);
      l["kind"] = has_link(file.get(), "kp") ? "kp" : has_link(file.get(), "joints") ? "corpus" : "hdf5";
      const std::string text = l.dump(-1, ' ', false, json::error_handler_t::replace);
      send_to_parent(out_fd, text.data(), text.size());
    });
    json l = json::parse(listing);
    for (const char* key : {"datasets", "attributes", "kind"}) d[key] = std::move(l[key]);
  }
  try {
    if (d["kind"] == "corpus") d["summary"] = corpus_summary(path);
    if (d["kind"] == "kp") d["summary"] = kp_summary(path);
  } catch (const Error& e) {
    d["problem"] = one_line(e.what());  // an error line: also UTF-8, as JSON needs
  }
  return d;
}

std::string describe_h5_text(const std::string& path) {
  const json d = describe_h5(path);
  const std::string kind = d["kind"] == "kp" ? "KP file" : d["kind"] == "corpus" ? "corpus" : "HDF5 file";
  std::string out = one_line(path) + ": " + kind + ", " + format_bytes(d["file_bytes"].get<uint64_t>()) + "\n";
  out += summary_text(d);
  out += "datasets:\n";
  for (const json& e : d["datasets"]) out += dataset_text(e);
  out += "attributes:\n";
  for (const auto& [name, value] : d["attributes"].items())
    out += "  " + one_line(name) + " = " + value.dump(-1, ' ', true, json::error_handler_t::replace) + "\n";
  return out;
}

}  // namespace kpe
