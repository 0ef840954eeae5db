#include "host/encode/features_file.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <span>

#include "engine/base/error.h"
#include "engine/base/shown_text.h"
#include "engine/encode/encoder.h"
#include "host/decode/h5_arrays.h"
#include "host/hdf5/h5.h"
#include "host/hdf5/hdf5_input.h"
#include "host/hdf5/kp_checks.h"
#include "host/hdf5/kp_file.h"
#include "host/hdf5/sequence_offsets.h"
#include "host/hdf5/stored_values.h"

namespace kpe {

struct FeaturesFile::Impl {
  std::string path, item;
  int64_t width = 0;
  std::optional<KpReader> kp_file;  // a KP file: its reader reads and checks /kp
  H5Handle file, rows;              // otherwise the rows dataset
  bool classes = false;             // rows are /kp int8 classes
  std::vector<int64_t> offsets, labels;
  std::vector<std::string> names;
  bool has_labels = false;

  // Opens the rows dataset and checks its type and shape; returns its frames.
  int64_t open_rows(const encode::EncoderConfig& config) {
    int64_t cache_bytes = 0;
    rows = open_row_dataset(file.get(), item.c_str() + 1, path, cache_bytes);
    const H5Handle type(H5Dget_type(rows.get()));
    const H5T_class_t cls = H5Tget_class(type.get());
    if (classes ? cls != H5T_INTEGER : cls != H5T_INTEGER && cls != H5T_FLOAT)
      throw InputError(path + ": dataset '" + item + "' must hold " + (classes ? "integer classes" : "numbers") +
                       ", not " + type_description(type.get()));
    const std::vector<hsize_t> shape = dataset_shape(rows.get());
    if (shape.size() != 2) throw InputError(path + ": dataset '" + item + "' must have shape [frames, input_dim]");
    check_width(static_cast<int64_t>(shape[1]), config);
    // A declared shape costs nothing; the file must store what it declares.
    stored_value_count(rows.get(), classes ? 1 : sizeof(float), path, "dataset '" + item + "'");
    return static_cast<int64_t>(shape[0]);
  }

  void check_width(int64_t columns, const encode::EncoderConfig& config) const {
    if (columns != config.input_dim)
      throw InputError(path + ": dataset '" + item + "' has " + std::to_string(columns) +
                       " columns, but the encoder's input_dim is " + std::to_string(config.input_dim));
  }

  // The sequence a row belongs to, for messages.
  std::string row_text(int64_t row) const {
    const auto after = std::upper_bound(offsets.begin(), offsets.end(), row);
    const int64_t s = after - offsets.begin() - 1;
    return "row " + std::to_string(row) + " (sequence " + shown_text(names[s]) + " frame " +
           std::to_string(row - offsets[s]) + ")";
  }
};

namespace {

// Where the rows are: /x, else (kp encoders) /kp, else `kpe decode`'s /out.
std::string rows_item_of(hid_t file, const std::string& path, const encode::EncoderConfig& config) {
  const bool kp = config.input == encode::InputKind::kp;
  if (has_link(file, "x")) return "/x";
  if (kp && has_link(file, "kp")) return "/kp";
  if (has_link(file, "out")) return "/out";
  throw InputError(path + ": missing dataset '/x' (the rows to encode" +
                   (kp ? std::string(", or a KP file's '/kp'") : std::string()) + ", or kpe decode's '/out')");
}

}  // namespace

FeaturesFile::FeaturesFile(const std::string& path, const encode::EncoderConfig& config)
    : impl_(std::make_unique<Impl>()) {
  Impl& f = *impl_;
  Hdf5Lock lock;
  f.path = path;
  f.width = config.input_dim;
  Hdf5Input input = open_hdf5_file(path);
  f.file = std::move(input.file);
  f.item = rows_item_of(f.file.get(), path, config);
  f.classes = f.item == "/kp";
  int64_t frames = 0;
  if (f.classes && has_link(f.file.get(), "phrases")) {
    f.kp_file.emplace(KpReader::open(path));
    f.check_width(f.kp_file->width(), config);
    frames = f.kp_file->frames();
    f.offsets = f.kp_file->offsets();
    f.names = f.kp_file->names();
  } else {
    frames = f.open_rows(config);
    f.offsets = read_int64_dataset(f.file.get(), "offsets", path);
    if (has_link(f.file.get(), "names")) {
      f.names = read_string_dataset(f.file.get(), "names", path, &input.inventory);
    } else {
      for (size_t s = 0; s + 1 < f.offsets.size(); ++s) f.names.push_back(std::to_string(s));
    }
    check_sequence_offsets(path, f.offsets, f.names, frames, f.item, 1);
  }
  f.has_labels = has_link(f.file.get(), "labels");
  if (f.has_labels) {
    f.labels = read_int64_dataset(f.file.get(), "labels", path);
    if (f.labels.size() != f.names.size())
      throw InputError(path + ": dataset '/labels' has " + std::to_string(f.labels.size()) + " entries but '/offsets' describes " +
                       std::to_string(f.names.size()) + " sequences");
  }
  // Labels reach the encoder only when it is class-conditional; otherwise
  // they only pass to the output (/y, for a class-conditional decoder).
  encode::check_sequences(f.offsets, config.num_classes > 0 ? std::span<const int64_t>(f.labels) : std::span<const int64_t>(),
                          config, path, f.names);
}

FeaturesFile::~FeaturesFile() {
  Hdf5Lock lock;
  impl_.reset();
}

const std::string& FeaturesFile::path() const { return impl_->path; }
const std::string& FeaturesFile::rows_item() const { return impl_->item; }
int64_t FeaturesFile::count() const { return static_cast<int64_t>(impl_->names.size()); }
const std::vector<int64_t>& FeaturesFile::offsets() const { return impl_->offsets; }
const std::vector<std::string>& FeaturesFile::names() const { return impl_->names; }
const std::vector<int64_t>& FeaturesFile::labels() const { return impl_->labels; }
bool FeaturesFile::has_labels() const { return impl_->has_labels; }

std::vector<float> FeaturesFile::read_sequences(int64_t first, int64_t count) const {
  const Impl& f = *impl_;
  const int64_t row0 = f.offsets[first], rows = f.offsets[first + count] - row0;
  std::vector<float> values(static_cast<size_t>(rows * f.width));
  if (f.classes) {
    std::vector<int8_t> classes;
    if (f.kp_file) {
      classes = f.kp_file->read_kp(row0, rows);
    } else {
      Hdf5Lock lock;
      classes.resize(values.size());
      read_matrix_rows(f.rows.get(), H5T_NATIVE_INT8, row0, rows, f.width, classes.data(), f.path, "dataset '/kp'");
      check_kp_classes(f.path, classes, row0, static_cast<int>(f.width));
    }
    std::copy(classes.begin(), classes.end(), values.begin());
    return values;
  }
  {
    Hdf5Lock lock;
    read_matrix_rows(f.rows.get(), H5T_NATIVE_FLOAT, row0, rows, f.width, values.data(), f.path,
                     "dataset '" + f.item + "'");
  }
  for (size_t i = 0; i < values.size(); ++i)
    if (!std::isfinite(values[i]))
      throw InputError(f.path + ": dataset '" + f.item + "' " + f.row_text(row0 + static_cast<int64_t>(i) / f.width) +
                       " column " + std::to_string(static_cast<int64_t>(i) % f.width) + " is " +
                       std::to_string(values[i]) + ", not a finite number");
  return values;
}

}  // namespace kpe
