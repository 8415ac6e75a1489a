#include "study/h5.h"

#include <cstring>
#include <sstream>

namespace drumseg::h5 {
namespace {

// HDF5 prints its error stack on every failed call; we report errors ourselves.
void quiet() {
  static bool done = [] {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    return true;
  }();
  (void)done;
}

hid_t check(hid_t id, const std::string& what) {
  if (id < 0) throw Error("HDF5: " + what);
  return id;
}

void check(herr_t rc, const std::string& what) {
  if (rc < 0) throw Error("HDF5: " + what);
}

Handle plist(hid_t cls) {
  Handle p(check(H5Pcreate(cls), "cannot create a property list"), H5Pclose);
  check(H5Pset_obj_track_times(p.id(), false), "cannot turn timestamps off");
  return p;
}

Handle stringType() {
  Handle t(check(H5Tcopy(H5T_C_S1), "cannot copy the string type"), H5Tclose);
  check(H5Tset_size(t.id(), H5T_VARIABLE), "cannot make a variable-length string type");
  check(H5Tset_cset(t.id(), H5T_CSET_UTF8), "cannot set UTF-8");
  return t;
}

Handle simpleSpace(const std::vector<hsize_t>& dims) {
  if (dims.empty()) return Handle(check(H5Screate(H5S_SCALAR), "cannot create a dataspace"), H5Sclose);
  return Handle(check(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr),
                      "cannot create a dataspace"),
                H5Sclose);
}

template <class T>
void writeArray(hid_t loc, const std::string& name, hid_t memType, hid_t fileType, std::span<const T> data,
                std::vector<hsize_t> dims, bool compress) {
  if (dims.empty()) dims = {static_cast<hsize_t>(data.size())};
  hsize_t total = 1;
  for (hsize_t d : dims) total *= d;
  if (total != data.size()) throw Error("HDF5: " + name + ": dims do not match the data size");
  Handle space = simpleSpace(dims);
  Handle dcpl = plist(H5P_DATASET_CREATE);
  if (compress && total > 0) {
    std::vector<hsize_t> chunk = dims;
    // Chunks of at most ~1 MiB along the first axis.
    hsize_t row = total / dims[0];
    chunk[0] = std::max<hsize_t>(1, std::min<hsize_t>(dims[0], (1u << 20) / (sizeof(T) * std::max<hsize_t>(row, 1))));
    check(H5Pset_chunk(dcpl.id(), static_cast<int>(chunk.size()), chunk.data()), name + ": cannot chunk");
    check(H5Pset_shuffle(dcpl.id()), name + ": cannot set shuffle");
    check(H5Pset_deflate(dcpl.id(), 4), name + ": cannot set gzip");
  }
  Handle ds(check(H5Dcreate2(loc, name.c_str(), fileType, space.id(), H5P_DEFAULT, dcpl.id(), H5P_DEFAULT),
                  "cannot create dataset " + name + " in " + describe(loc)),
            H5Dclose);
  if (total > 0)
    check(H5Dwrite(ds.id(), memType, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()), "cannot write " + name);
}

Handle openDataset(hid_t loc, const std::string& name) {
  quiet();
  if (!exists(loc, name)) throw Error("HDF5: " + describe(loc) + ": no dataset '" + name + "'");
  return Handle(check(H5Dopen2(loc, name.c_str(), H5P_DEFAULT), "cannot open dataset " + name), H5Dclose);
}

template <class T>
std::vector<T> readArray(hid_t loc, const std::string& name, hid_t memType) {
  Handle ds = openDataset(loc, name);
  Handle space(check(H5Dget_space(ds.id()), "cannot get the dataspace of " + name), H5Sclose);
  hssize_t n = H5Sget_simple_extent_npoints(space.id());
  std::vector<T> out(static_cast<std::size_t>(n));
  if (n > 0) check(H5Dread(ds.id(), memType, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()), "cannot read " + name);
  return out;
}

Handle openAttribute(hid_t obj, const std::string& name) {
  quiet();
  if (H5Aexists(obj, name.c_str()) <= 0) throw Error("HDF5: " + describe(obj) + ": no attribute '" + name + "'");
  return Handle(check(H5Aopen(obj, name.c_str(), H5P_DEFAULT), "cannot open attribute " + name), H5Aclose);
}

void replaceAttribute(hid_t obj, const std::string& name) {
  if (H5Aexists(obj, name.c_str()) > 0) check(H5Adelete(obj, name.c_str()), "cannot replace attribute " + name);
}

template <class T>
void writeAttribute(hid_t obj, const std::string& name, hid_t memType, hid_t fileType, const T* data,
                    std::vector<hsize_t> dims) {
  quiet();
  replaceAttribute(obj, name);
  Handle space = simpleSpace(dims);
  Handle a(check(H5Acreate2(obj, name.c_str(), fileType, space.id(), H5P_DEFAULT, H5P_DEFAULT),
                 "cannot create attribute " + name + " on " + describe(obj)),
           H5Aclose);
  check(H5Awrite(a.id(), memType, data), "cannot write attribute " + name);
}

// Reads a string attribute or dataset of fixed or variable length.
std::vector<std::string> readStrings(hid_t obj, bool isAttribute) {
  Handle type(check(isAttribute ? H5Aget_type(obj) : H5Dget_type(obj), "cannot get a type"), H5Tclose);
  if (H5Tget_class(type.id()) != H5T_STRING) throw Error("HDF5: " + describe(obj) + ": not a string");
  Handle space(check(isAttribute ? H5Aget_space(obj) : H5Dget_space(obj), "cannot get a dataspace"), H5Sclose);
  std::size_t n = static_cast<std::size_t>(H5Sget_simple_extent_npoints(space.id()));
  std::vector<std::string> out;
  if (H5Tis_variable_str(type.id()) > 0) {
    Handle mem = stringType();
    std::vector<char*> ptrs(n, nullptr);
    check(isAttribute ? H5Aread(obj, mem.id(), ptrs.data())
                      : H5Dread(obj, mem.id(), H5S_ALL, H5S_ALL, H5P_DEFAULT, ptrs.data()),
          "cannot read strings of " + describe(obj));
    for (char* p : ptrs) out.emplace_back(p ? p : "");
    H5Dvlen_reclaim(mem.id(), space.id(), H5P_DEFAULT, ptrs.data());
  } else {
    std::size_t len = H5Tget_size(type.id());
    std::vector<char> buf(n * len + 1, '\0');
    check(isAttribute ? H5Aread(obj, type.id(), buf.data())
                      : H5Dread(obj, type.id(), H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data()),
          "cannot read strings of " + describe(obj));
    for (std::size_t i = 0; i < n; ++i) out.emplace_back(std::string(buf.data() + i * len, strnlen(buf.data() + i * len, len)));
  }
  return out;
}

}  // namespace

void Handle::reset() {
  if (id_ >= 0 && closer_) closer_(id_);
  id_ = -1;
}

File File::create(const std::string& path) {
  quiet();
  File f;
  Handle fcpl = plist(H5P_FILE_CREATE);
  f.h_ = Handle(check(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, fcpl.id(), H5P_DEFAULT), "cannot create " + path),
                H5Fclose);
  f.path_ = path;
  return f;
}

File File::openReadOnly(const std::string& path) {
  quiet();
  File f;
  f.h_ = Handle(check(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), "cannot open " + path +
                      " (missing or not an HDF5 file)"),
                H5Fclose);
  f.path_ = path;
  return f;
}

void File::flush() { check(H5Fflush(h_.id(), H5F_SCOPE_LOCAL), "cannot flush " + path_); }

Handle createGroup(hid_t loc, const std::string& path) {
  quiet();
  Handle gcpl = plist(H5P_GROUP_CREATE);
  Handle lcpl(check(H5Pcreate(H5P_LINK_CREATE), "cannot create a property list"), H5Pclose);
  check(H5Pset_create_intermediate_group(lcpl.id(), 1), "cannot set intermediate groups");
  return Handle(check(H5Gcreate2(loc, path.c_str(), lcpl.id(), gcpl.id(), H5P_DEFAULT),
                      "cannot create group " + path + " in " + describe(loc)),
                H5Gclose);
}

Handle openGroup(hid_t loc, const std::string& path) {
  quiet();
  if (!exists(loc, path)) throw Error("HDF5: " + describe(loc) + ": no group '" + path + "'");
  return Handle(check(H5Gopen2(loc, path.c_str(), H5P_DEFAULT), "cannot open group " + path), H5Gclose);
}

bool exists(hid_t loc, const std::string& path) {
  quiet();
  // H5Lexists needs every parent to exist, so check a, a/b, a/b/c in turn.
  for (std::size_t end = path.find('/', 1);; end = path.find('/', end + 1)) {
    const std::string prefix = path.substr(0, end);
    if (!prefix.empty() && prefix != "/" && H5Lexists(loc, prefix.c_str(), H5P_DEFAULT) <= 0) return false;
    if (end == std::string::npos) return true;
  }
}

void writeDoubles(hid_t loc, const std::string& name, std::span<const double> data, std::vector<hsize_t> dims,
                  bool compress) {
  writeArray(loc, name, H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, data, std::move(dims), compress);
}
void writeFloats(hid_t loc, const std::string& name, std::span<const float> data, std::vector<hsize_t> dims,
                 bool compress) {
  writeArray(loc, name, H5T_NATIVE_FLOAT, H5T_IEEE_F32LE, data, std::move(dims), compress);
}
void writeInt64s(hid_t loc, const std::string& name, std::span<const std::int64_t> data) {
  writeArray(loc, name, H5T_NATIVE_INT64, H5T_STD_I64LE, data, {}, false);
}
void writeUInt8s(hid_t loc, const std::string& name, std::span<const std::uint8_t> data) {
  writeArray(loc, name, H5T_NATIVE_UINT8, H5T_STD_U8LE, data, {}, false);
}
void writeDoubles2D(hid_t loc, const std::string& name, const double* data, hsize_t rows, hsize_t cols,
                    bool compress) {
  writeArray(loc, name, H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, std::span<const double>(data, rows * cols),
             {rows, cols}, compress);
}

void writeString(hid_t loc, const std::string& name, const std::string& text) {
  quiet();
  Handle t = stringType();
  Handle space = simpleSpace({});
  Handle dcpl = plist(H5P_DATASET_CREATE);
  Handle ds(check(H5Dcreate2(loc, name.c_str(), t.id(), space.id(), H5P_DEFAULT, dcpl.id(), H5P_DEFAULT),
                  "cannot create dataset " + name),
            H5Dclose);
  const char* p = text.c_str();
  check(H5Dwrite(ds.id(), t.id(), H5S_ALL, H5S_ALL, H5P_DEFAULT, &p), "cannot write " + name);
}

FrameDataset::FrameDataset(hid_t loc, const std::string& name, hsize_t frames, hsize_t rows, hsize_t cols)
    : rows_(rows), cols_(cols) {
  quiet();
  hsize_t dims[3] = {frames, rows, cols};
  Handle space(check(H5Screate_simple(3, dims, nullptr), "cannot create a dataspace"), H5Sclose);
  Handle dcpl = plist(H5P_DATASET_CREATE);
  if (frames > 0 && rows > 0) {
    hsize_t chunk[3] = {1, rows, cols};
    check(H5Pset_chunk(dcpl.id(), 3, chunk), name + ": cannot chunk");
    check(H5Pset_shuffle(dcpl.id()), name + ": cannot set shuffle");
    check(H5Pset_deflate(dcpl.id(), 4), name + ": cannot set gzip");
  }
  ds_ = Handle(check(H5Dcreate2(loc, name.c_str(), H5T_IEEE_F32LE, space.id(), H5P_DEFAULT, dcpl.id(), H5P_DEFAULT),
                     "cannot create dataset " + name),
               H5Dclose);
}

void FrameDataset::write(hsize_t frame, std::span<const float> values) {
  if (values.size() != rows_ * cols_) throw Error("HDF5: frame of the wrong size");
  Handle fspace(check(H5Dget_space(ds_.id()), "cannot get a dataspace"), H5Sclose);
  hsize_t start[3] = {frame, 0, 0}, count[3] = {1, rows_, cols_};
  check(H5Sselect_hyperslab(fspace.id(), H5S_SELECT_SET, start, nullptr, count, nullptr), "cannot select a frame");
  Handle mspace(check(H5Screate_simple(3, count, nullptr), "cannot create a dataspace"), H5Sclose);
  check(H5Dwrite(ds_.id(), H5T_NATIVE_FLOAT, mspace.id(), fspace.id(), H5P_DEFAULT, values.data()),
        "cannot write frame " + std::to_string(frame));
}

void setAttribute(hid_t obj, const std::string& name, double v) {
  writeAttribute(obj, name, H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, &v, {});
}
void setAttribute(hid_t obj, const std::string& name, std::int64_t v) {
  writeAttribute(obj, name, H5T_NATIVE_INT64, H5T_STD_I64LE, &v, {});
}
void setAttribute(hid_t obj, const std::string& name, const std::string& v) {
  Handle t = stringType();
  const char* p = v.c_str();
  writeAttribute(obj, name, t.id(), t.id(), &p, {});
}
void setAttribute(hid_t obj, const std::string& name, const char* v) { setAttribute(obj, name, std::string(v)); }
void setAttribute(hid_t obj, const std::string& name, std::span<const double> v) {
  writeAttribute(obj, name, H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, v.data(), {static_cast<hsize_t>(v.size())});
}
void setAttribute(hid_t obj, const std::string& name, std::span<const std::int64_t> v) {
  writeAttribute(obj, name, H5T_NATIVE_INT64, H5T_STD_I64LE, v.data(), {static_cast<hsize_t>(v.size())});
}
void setStringListAttribute(hid_t obj, const std::string& name, const std::vector<std::string>& v) {
  Handle t = stringType();
  std::vector<const char*> ptrs;
  for (const auto& s : v) ptrs.push_back(s.c_str());
  writeAttribute(obj, name, t.id(), t.id(), ptrs.data(), {static_cast<hsize_t>(v.size())});
}

bool hasAttribute(hid_t obj, const std::string& name) {
  quiet();
  return H5Aexists(obj, name.c_str()) > 0;
}

double readDoubleAttribute(hid_t obj, const std::string& name) {
  Handle a = openAttribute(obj, name);
  double v = 0;
  check(H5Aread(a.id(), H5T_NATIVE_DOUBLE, &v), "cannot read attribute " + name + " of " + describe(obj));
  return v;
}

std::int64_t readInt64Attribute(hid_t obj, const std::string& name) {
  Handle a = openAttribute(obj, name);
  std::int64_t v = 0;
  check(H5Aread(a.id(), H5T_NATIVE_INT64, &v), "cannot read attribute " + name + " of " + describe(obj));
  return v;
}

std::string readStringAttribute(hid_t obj, const std::string& name) {
  Handle a = openAttribute(obj, name);
  auto v = readStrings(a.id(), true);
  return v.empty() ? std::string() : v.front();
}

std::vector<std::string> readStringListAttribute(hid_t obj, const std::string& name) {
  Handle a = openAttribute(obj, name);
  return readStrings(a.id(), true);
}

std::vector<hsize_t> datasetDims(hid_t loc, const std::string& name) {
  Handle ds = openDataset(loc, name);
  Handle space(check(H5Dget_space(ds.id()), "cannot get a dataspace"), H5Sclose);
  int rank = H5Sget_simple_extent_ndims(space.id());
  std::vector<hsize_t> dims(static_cast<std::size_t>(std::max(rank, 0)));
  if (rank > 0) H5Sget_simple_extent_dims(space.id(), dims.data(), nullptr);
  return dims;
}

std::vector<double> readDoubles(hid_t loc, const std::string& name) {
  return readArray<double>(loc, name, H5T_NATIVE_DOUBLE);
}
std::vector<float> readFloats(hid_t loc, const std::string& name) { return readArray<float>(loc, name, H5T_NATIVE_FLOAT); }
std::vector<std::int64_t> readInt64s(hid_t loc, const std::string& name) {
  return readArray<std::int64_t>(loc, name, H5T_NATIVE_INT64);
}
std::vector<std::uint8_t> readUInt8s(hid_t loc, const std::string& name) {
  return readArray<std::uint8_t>(loc, name, H5T_NATIVE_UINT8);
}

std::string readString(hid_t loc, const std::string& name) {
  Handle ds = openDataset(loc, name);
  auto v = readStrings(ds.id(), false);
  return v.empty() ? std::string() : v.front();
}

void readFrame(hid_t loc, const std::string& name, hsize_t frame, std::vector<float>& out) {
  Handle ds = openDataset(loc, name);
  Handle fspace(check(H5Dget_space(ds.id()), "cannot get a dataspace"), H5Sclose);
  if (H5Sget_simple_extent_ndims(fspace.id()) != 3)
    throw Error("HDF5: " + describe(loc) + "/" + name + ": expected a [frames][particles][3] dataset");
  hsize_t dims[3];
  H5Sget_simple_extent_dims(fspace.id(), dims, nullptr);
  if (frame >= dims[0])
    throw Error("HDF5: " + name + ": frame " + std::to_string(frame) + " out of range (" + std::to_string(dims[0]) +
                " frames)");
  hsize_t start[3] = {frame, 0, 0}, count[3] = {1, dims[1], dims[2]};
  check(H5Sselect_hyperslab(fspace.id(), H5S_SELECT_SET, start, nullptr, count, nullptr), "cannot select a frame");
  Handle mspace(check(H5Screate_simple(3, count, nullptr), "cannot create a dataspace"), H5Sclose);
  out.resize(dims[1] * dims[2]);
  check(H5Dread(ds.id(), H5T_NATIVE_FLOAT, mspace.id(), fspace.id(), H5P_DEFAULT, out.data()),
        "cannot read frame " + std::to_string(frame) + " of " + name);
}

std::string describe(hid_t obj) {
  char file[1024] = "", name[1024] = "";
  H5Fget_name(obj, file, sizeof file);
  H5Iget_name(obj, name, sizeof name);
  return std::string(file) + ":" + name;
}

}  // namespace drumseg::h5
