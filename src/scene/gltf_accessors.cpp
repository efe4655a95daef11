// glTF accessors: the component types and element types glTF allows, and
// the checks that every byte an accessor (sparse substitutions included)
// reads lies inside its buffer views, before any is read; then the decoding
// into floats and integers. The base of the Converter (gltf_private.hpp),
// which reads every vertex attribute, index, key and matrix through it.
#include <algorithm>
#include <cstring>
#include <string>
#include <vector>

#include "scene/gltf_private.hpp"

namespace tessera::scene::gltf {

uint32_t component_bytes(int type) {
  switch (type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return 1;
    case TINYGLTF_COMPONENT_TYPE_SHORT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
      return 2;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
    case TINYGLTF_COMPONENT_TYPE_FLOAT:
      return 4;
    default:
      return 0;  // INT and DOUBLE are not glTF 2.0 accessor types
  }
}

const char* component_name(int type) {
  switch (type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
      return "BYTE";
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return "UNSIGNED_BYTE";
    case TINYGLTF_COMPONENT_TYPE_SHORT:
      return "SHORT";
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
      return "UNSIGNED_SHORT";
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
      return "UNSIGNED_INT";
    case TINYGLTF_COMPONENT_TYPE_FLOAT:
      return "FLOAT";
    default:
      return "an unknown component type";
  }
}

const char* type_name(int type) {
  switch (type) {
    case TINYGLTF_TYPE_SCALAR:
      return "SCALAR";
    case TINYGLTF_TYPE_VEC2:
      return "VEC2";
    case TINYGLTF_TYPE_VEC3:
      return "VEC3";
    case TINYGLTF_TYPE_VEC4:
      return "VEC4";
    case TINYGLTF_TYPE_MAT2:
      return "MAT2";
    case TINYGLTF_TYPE_MAT3:
      return "MAT3";
    case TINYGLTF_TYPE_MAT4:
      return "MAT4";
    default:
      return "an unknown type";
  }
}

uint32_t type_components(int type) {
  const int32_t n = tg::GetNumComponentsInType(uint32_t(type));
  return n > 0 ? uint32_t(n) : 0;
}

double raw_component(const uint8_t* p, int type) {
  switch (type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
      return double(int8_t(p[0]));
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return double(p[0]);
    case TINYGLTF_COMPONENT_TYPE_SHORT:
      return double(int16_t(uint16_t(p[0] | p[1] << 8)));
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
      return double(uint16_t(p[0] | p[1] << 8));
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
      return double(read_u32(p));
    default: {
      const uint32_t bits = read_u32(p);
      float f;
      std::memcpy(&f, &bits, sizeof f);
      return double(f);
    }
  }
}

float normalized_value(double c, int type) {
  switch (type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
      return float(std::max(c / 127.0, -1.0));
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return float(c / 255.0);
    case TINYGLTF_COMPONENT_TYPE_SHORT:
      return float(std::max(c / 32767.0, -1.0));
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
      return float(c / 65535.0);
    default:
      return float(c);
  }
}

Status Accessors::check_buffer_views() const {
  for (size_t i = 0; i < g_.bufferViews.size(); ++i) {
    const tg::BufferView& view = g_.bufferViews[i];
    const std::string name = "buffer view " + std::to_string(i);
    if (view.buffer < 0 || size_t(view.buffer) >= g_.buffers.size()) {
      return bad(name + " refers to buffer " + std::to_string(view.buffer) + " but the file has " +
                 std::to_string(g_.buffers.size()));
    }
    const uint64_t held = g_.buffers[size_t(view.buffer)].data.size();
    const uint64_t offset = view.byteOffset, length = view.byteLength;
    if (length == 0) return bad(name + " has byteLength 0");
    if (offset > held || length > held - offset) {
      return bad(name + " spans bytes " + byte_range(offset, length) + " of buffer " + std::to_string(view.buffer) +
                 ", which holds " + std::to_string(held));
    }
    if (view.byteStride != 0 && (view.byteStride < 4 || view.byteStride > 252 || view.byteStride % 4 != 0)) {
      return bad(name + " has byteStride " + std::to_string(view.byteStride) +
                 ": it must be a multiple of 4 from 4 to 252");
    }
  }
  return {};
}

// Checks accessor `index`, used as `use`, against `types` (its allowed
// element types), `values` and `max_count`, and every byte it reads
// against its buffer views; `out` then reads it safely.
Status Accessors::check_accessor(int index, const std::string& use, std::initializer_list<int> types, Values values,
                                 uint64_t max_count, CheckedAccessor* out) const {
  if (index < 0 || size_t(index) >= g_.accessors.size()) {
    return bad(use + " refers to accessor " + std::to_string(index) + " but the file has " +
               std::to_string(g_.accessors.size()));
  }
  const tg::Accessor& a = g_.accessors[size_t(index)];
  const std::string name = "accessor " + std::to_string(index) + " (" + use + ")";
  if (std::find(types.begin(), types.end(), a.type) == types.end()) {
    std::string allowed;
    for (int t : types) allowed += (allowed.empty() ? "" : " or ") + std::string(type_name(t));
    return bad(name + " is " + type_name(a.type) + ", not " + allowed);
  }
  const uint32_t csize = component_bytes(a.componentType);
  if (csize == 0) return bad(name + " has component type " + std::to_string(a.componentType));
  const int ct = a.componentType;
  const bool is_float = ct == TINYGLTF_COMPONENT_TYPE_FLOAT;
  const bool is_unsigned = ct == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE ||
                           ct == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT || ct == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
  if (a.normalized && (is_float || ct == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)) {
    return bad(name + " is " + component_name(ct) + " and normalized, which glTF does not allow");
  }
  bool accepted = false;
  switch (values) {
    case Values::kFloat:
      accepted = is_float;
      break;
    case Values::kReal:
      accepted = true;
      break;
    case Values::kUnsigned:
      accepted = is_unsigned && !a.normalized;
      break;
    case Values::kJointIndex:
      accepted = !a.normalized &&
                 (ct == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE || ct == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT);
      break;
  }
  if (!accepted) {
    return bad(name + " is " + (a.normalized ? "normalized " : "") + component_name(ct) +
               ", which this use does not accept");
  }
  // Matrices of 1- and 2-byte components pad their columns; the only
  // matrices read here are MAT4 FLOAT, where no padding arises.
  if ((a.type == TINYGLTF_TYPE_MAT2 || a.type == TINYGLTF_TYPE_MAT3 || a.type == TINYGLTF_TYPE_MAT4) && !is_float) {
    return bad(name + " is a matrix of " + component_name(ct) + ", which this loader does not read");
  }
  const uint64_t count = a.count;
  if (count == 0) return bad(name + " has count 0");
  if (count > max_count) {
    return too_big(name + " has " + std::to_string(count) + " elements, above the limit of " +
                   std::to_string(max_count));
  }
  const uint32_t components = type_components(a.type);
  const uint64_t element = uint64_t(csize) * components;

  CheckedAccessor c;
  c.component_type = ct;
  c.normalized = a.normalized;
  c.components = components;
  c.count = count;
  if (a.bufferView >= 0) {
    if (size_t(a.bufferView) >= g_.bufferViews.size()) {
      return bad(name + " refers to buffer view " + std::to_string(a.bufferView) + " but the file has " +
                 std::to_string(g_.bufferViews.size()));
    }
    const tg::BufferView& view = g_.bufferViews[size_t(a.bufferView)];
    const uint64_t stride = view.byteStride != 0 ? view.byteStride : element;
    if (stride < element) {
      return bad(name + ": buffer view " + std::to_string(a.bufferView) + " has byteStride " + std::to_string(stride) +
                 ", smaller than the " + std::to_string(element) + "-byte element");
    }
    // With count under 2^48 (whatever limits the caller set) and stride
    // at most 252, the span below cannot overflow 64 bits.
    if (count > (uint64_t(1) << 48)) return too_big(name + " has " + std::to_string(count) + " elements");
    const uint64_t offset = a.byteOffset;
    const uint64_t span = (count - 1) * stride + element;
    if (offset > view.byteLength || span > view.byteLength - offset) {
      return bad(name + " reads bytes " + byte_range(offset, span) + " of buffer view " + std::to_string(a.bufferView) +
                 ", which holds " + std::to_string(view.byteLength));
    }
    c.data = view_data(size_t(a.bufferView)) + offset;
    c.stride = stride;
  }
  if (a.sparse.isSparse) {
    if (Status s = check_sparse(a, name, element, &c); !s) return s;
  }
  *out = c;
  return {};
}

Status Accessors::check_sparse(const tg::Accessor& a, const std::string& name, uint64_t element,
                               CheckedAccessor* c) const {
  const int64_t count = a.sparse.count;
  if (count < 1 || uint64_t(count) > c->count) {
    return bad(name + " has sparse.count " + std::to_string(count) + ": it must be 1.." + std::to_string(c->count));
  }
  const int index_type = a.sparse.indices.componentType;
  if (index_type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE && index_type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
      index_type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT) {
    return bad(name + " has sparse indices of component type " + std::to_string(index_type) +
               ": they must be UNSIGNED_BYTE, UNSIGNED_SHORT or UNSIGNED_INT");
  }
  auto locate = [&](const char* what, int view, int offset, uint64_t bytes, const uint8_t** data) -> Status {
    if (view < 0 || size_t(view) >= g_.bufferViews.size()) {
      return bad(name + ": sparse " + what + " refer to buffer view " + std::to_string(view) + " but the file has " +
                 std::to_string(g_.bufferViews.size()));
    }
    const uint64_t length = g_.bufferViews[size_t(view)].byteLength;
    if (offset < 0 || uint64_t(offset) > length || bytes > length - uint64_t(offset)) {
      return bad(name + ": sparse " + what + " read bytes " + byte_range(uint64_t(int64_t(offset)), bytes) +
                 " of buffer view " + std::to_string(view) + ", which holds " + std::to_string(length));
    }
    *data = view_data(size_t(view)) + offset;
    return {};
  };
  if (Status s = locate("indices", a.sparse.indices.bufferView, a.sparse.indices.byteOffset,
                        uint64_t(count) * component_bytes(index_type), &c->sparse_indices);
      !s) {
    return s;
  }
  if (Status s = locate("values", a.sparse.values.bufferView, a.sparse.values.byteOffset, uint64_t(count) * element,
                        &c->sparse_values);
      !s) {
    return s;
  }
  c->sparse_count = uint64_t(count);
  c->sparse_index_type = index_type;
  for (uint64_t i = 0; i < c->sparse_count; ++i) {
    const uint64_t at = c->sparse_index(i);
    if (at >= c->count) {
      return bad(name + ": sparse index " + std::to_string(i) + " is " + std::to_string(at) + " but the accessor has " +
                 std::to_string(c->count) + " elements");
    }
    if (i > 0 && at <= c->sparse_index(i - 1)) {
      return bad(name + ": sparse indices are not strictly increasing (index " + std::to_string(i) + " is " +
                 std::to_string(at) + ")");
    }
  }
  return {};
}

// The accessor as floats, count x components.
Status Accessors::decode_floats(const CheckedAccessor& c, std::vector<float>* out) {
  if (Status s = allocate(out, c.count * c.components, 0.0f); !s) return s;
  for_each_component(c, [&](size_t i, uint32_t k, double raw) { (*out)[i * c.components + k] = as_float(c, raw); });
  return {};
}

// The accessor's integers (indices, joints), count x components.
Status Accessors::decode_integers(const CheckedAccessor& c, std::vector<uint32_t>* out) {
  if (Status s = allocate(out, c.count * c.components, 0u); !s) return s;
  for_each_component(c, [&](size_t i, uint32_t k, double raw) { (*out)[i * c.components + k] = uint32_t(raw); });
  return {};
}

}  // namespace tessera::scene::gltf
