// kpe.catalog, kpe.available: the phrases behind the KP columns.
#include "engine/kp/catalog.h"
#include "engine/kp/phrase_availability.h"
#include "engine/motion/skeleton.h"
#include "host/python/bindings.h"

namespace kpe::python {
namespace {

bool has_axis(PhraseType t) { return t == PhraseType::pp || t == PhraseType::prpp || t == PhraseType::lop || t == PhraseType::gvp; }

py::list catalog(const std::string& profile) {
  py::list out;
  const Catalog& c = Catalog::get(profile_from_id(profile));
  for (int column = 0; column < c.size(); ++column) {
    const Phrase& p = c[column];
    py::list joints;
    for (Joint j : p.joints()) joints.append(std::string(joint_id(j)));
    py::dict d;
    d["column"] = column;
    d["id"] = p.id();
    d["type"] = std::string(type_id(p.type));
    d["joints"] = joints;
    d["axis"] = has_axis(p.type) ? py::object(py::str(std::string(axis_id(p.axis)))) : py::object(py::none());
    d["positive"] = p.text(1);
    d["negative"] = p.text(-1);
    out.append(d);
  }
  return out;
}

py::array_t<bool> available(const std::string& skeleton, const std::string& profile) {
  const std::vector<uint8_t> mask =
      phrase_availability(skeleton_by_name(skeleton), Catalog::get(profile_from_id(profile)));
  py::array_t<bool> out(static_cast<py::ssize_t>(mask.size()));
  for (size_t i = 0; i < mask.size(); ++i) out.mutable_data()[i] = mask[i] != 0;
  return out;
}

}  // namespace

void bind_catalog(py::module_& m) {
  using namespace py::literals;
  m.def("catalog", &catalog, py::kw_only(), "profile"_a = "paper",
        R"doc(The 392 phrases in KP column order, one dict each: column, id
("pp:left_wrist:ud"), type (pp, pdp, prpp, lop, lap, gvp), joints (the
joint identifiers the indicator reads), axis ("rl", "fb", "ud"; None for
pdp and lap), positive and negative (the texts of classes +1 and -1).
profile: "paper" (default) or "official" (its own GVP column order).)doc");
  m.def("available", &available, "skeleton"_a, py::kw_only(), "profile"_a = "paper",
        R"doc(bool [392]: the phrases a skeleton can express (every joint they
read exists in it); kpe.extract writes 0 in the others.)doc");
}

}  // namespace kpe::python
