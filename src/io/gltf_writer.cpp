// solution.glb: binary glTF 2.0 by hand, the JSON chunk from nlohmann-json.
#include "penumbra/io/gltf_writer.hpp"

#include "penumbra/io/png_writer.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <bit>
#include <cstring>
#include <fstream>
#include <limits>
#include <map>
#include <stdexcept>

namespace penumbra {

namespace {

using Json = nlohmann::ordered_json;

// glTF 2.0 constants (sec. 4.4.3, 5.1.3, 5.11.1, 5.24.4)
constexpr std::uint32_t glb_magic = 0x46546C67, glb_version = 2, chunk_json = 0x4E4F534A, chunk_bin = 0x004E4942;
constexpr int component_float = 5126, component_uint = 5125;
constexpr int target_array_buffer = 34962, target_element_array_buffer = 34963, mode_triangles = 4;
constexpr std::size_t vec3_bytes = 3 * sizeof(float);

/// Bytes in file order: little-endian values, padding to 4 bytes.
class ByteSink {
public:
  template <class T>
  void put(T value) {
    static_assert(std::endian::native == std::endian::little, "big-endian hosts need a byte swap here");
    char bytes[sizeof(T)];
    std::memcpy(bytes, &value, sizeof(T));
    m_bytes.append(bytes, sizeof(T));
  }
  void append(const std::string& s) { m_bytes += s; }
  void pad_to_4(char fill) { m_bytes.append((4 - m_bytes.size() % 4) % 4, fill); }
  std::size_t size() const { return m_bytes.size(); }
  const std::string& bytes() const { return m_bytes; }

private:
  std::string m_bytes;
};

void check_input(const std::vector<PlyVertex>& vertices, const std::vector<PlyTriangle>& triangles,
                 const GltfObjects& objects) {
  if (objects.triangle_object.size() != triangles.size())
    throw std::invalid_argument("glb: " + std::to_string(objects.triangle_object.size()) + " object indices for " +
                                std::to_string(triangles.size()) + " triangles");
  for (int o : objects.triangle_object)
    if (o < 0 || static_cast<std::size_t>(o) >= objects.names.size())
      throw std::invalid_argument("glb: triangle refers to missing object " + std::to_string(o));
  for (const PlyTriangle& t : triangles)
    for (std::uint32_t v : t.vertices)
      if (v >= vertices.size())
        throw std::invalid_argument("glb: triangle refers to missing vertex " + std::to_string(v));
}

/// The vertex data, three float VEC3 arrays one after the other: positions, COLOR_0, _RADIANCE.
void put_vertex_data(ByteSink& bin, const std::vector<PlyVertex>& vertices) {
  for (const PlyVertex& v : vertices)
    for (float f : v.position) bin.put(f);
  for (const PlyVertex& v : vertices)
    for (std::uint8_t c : v.colour) bin.put(static_cast<float>(decode_srgb(c)));
  for (const PlyVertex& v : vertices)
    for (float f : v.radiance) bin.put(f);
}

Json vec3_accessor(int view, std::size_t first, std::size_t count) {
  return Json{{"bufferView", view},
              {"byteOffset", first * vec3_bytes},
              {"componentType", component_float},
              {"count", count},
              {"type", "VEC3"}};
}

/// One triangle primitive of the faces `run` (accessors added to doc, indices appended to bin, whose
/// index view starts at `index_view_start`).
Json add_primitive(Json& doc, ByteSink& bin, std::size_t index_view_start, const std::vector<PlyVertex>& vertices,
                   const std::vector<PlyTriangle>& triangles, const std::vector<std::size_t>& run) {
  // Vertex range [first, last] the faces use
  std::uint32_t first = triangles[run.front()].vertices[0], last = first;
  for (std::size_t t : run)
    for (std::uint32_t v : triangles[t].vertices) first = std::min(first, v), last = std::max(last, v);
  const std::size_t count = last - first + 1;

  // POSITION bounds over that range, exactly the stored floats
  std::array<float, 3> lo = vertices[first].position, hi = lo;
  for (std::size_t v = first; v <= last; ++v)
    for (std::size_t k = 0; k < 3; ++k)
      lo[k] = std::min(lo[k], vertices[v].position[k]), hi[k] = std::max(hi[k], vertices[v].position[k]);

  // Indices relative to first, with the per-face extras in the same order
  Json level = Json::array(), polygon = Json::array();
  const std::size_t index_offset = bin.size() - index_view_start;
  for (std::size_t t : run) {
    for (std::uint32_t v : triangles[t].vertices) bin.put(static_cast<std::uint32_t>(v - first));
    level.push_back(triangles[t].level);
    polygon.push_back(triangles[t].polygon);
  }

  const std::size_t a = doc["accessors"].size();
  Json position = vec3_accessor(0, first, count);
  position["min"] = {lo[0], lo[1], lo[2]};
  position["max"] = {hi[0], hi[1], hi[2]};
  doc["accessors"].push_back(position);
  doc["accessors"].push_back(vec3_accessor(1, first, count));
  doc["accessors"].push_back(vec3_accessor(2, first, count));
  doc["accessors"].push_back(Json{{"bufferView", 3},
                                  {"byteOffset", index_offset},
                                  {"componentType", component_uint},
                                  {"count", 3 * run.size()},
                                  {"type", "SCALAR"}});
  return Json{{"attributes", {{"POSITION", a}, {"COLOR_0", a + 1}, {"_RADIANCE", a + 2}}},
              {"indices", a + 3},
              {"material", 0},
              {"mode", mode_triangles},
              {"extras", {{"level", level}, {"polygon", polygon}}}};
}

/// The faces of each object in face order, cut into runs of consecutive faces (a solver's vertices
/// are numbered polygon by polygon, so a run's vertices are one range, without another object's).
std::vector<std::vector<std::vector<std::size_t>>> object_runs(const GltfObjects& objects) {
  std::vector<std::vector<std::vector<std::size_t>>> runs(objects.names.size());
  for (std::size_t t = 0; t < objects.triangle_object.size(); ++t) {
    auto& mine = runs[static_cast<std::size_t>(objects.triangle_object[t])];
    if (t == 0 || objects.triangle_object[t - 1] != objects.triangle_object[t]) mine.emplace_back();
    mine.back().push_back(t);
  }
  return runs;
}

/// The buffer, its four views, and per object with faces its accessors, mesh and node.
std::string add_geometry(Json& doc, const std::vector<PlyVertex>& vertices, const std::vector<PlyTriangle>& triangles,
                         const GltfObjects& objects) {
  ByteSink bin;
  put_vertex_data(bin, vertices);
  const std::size_t vertex_view = vertices.size() * vec3_bytes, index_start = bin.size();
  for (int view = 0; view < 3; ++view)
    doc["bufferViews"].push_back(Json{{"buffer", 0},
                                      {"byteOffset", static_cast<std::size_t>(view) * vertex_view},
                                      {"byteLength", vertex_view},
                                      {"byteStride", vec3_bytes},
                                      {"target", target_array_buffer}});

  // One object after the other, each a mesh of one primitive per run
  const auto runs = object_runs(objects);
  for (std::size_t o = 0; o < runs.size(); ++o) {
    if (runs[o].empty()) continue;
    Json primitives = Json::array();
    for (const auto& run : runs[o])
      primitives.push_back(add_primitive(doc, bin, index_start, vertices, triangles, run));
    doc["scenes"][0]["nodes"].push_back(doc["nodes"].size());
    doc["nodes"].push_back(Json{{"name", objects.names[o]}, {"mesh", doc["meshes"].size()}});
    doc["meshes"].push_back(Json{{"name", objects.names[o]}, {"primitives", primitives}});
  }
  doc["bufferViews"].push_back(Json{{"buffer", 0},
                                    {"byteOffset", index_start},
                                    {"byteLength", bin.size() - index_start},
                                    {"target", target_element_array_buffer}});
  doc["buffers"] = Json::array({Json{{"byteLength", bin.size()}}});
  return bin.bytes();
}

/// The JSON chunk's text: compact, a name that is not UTF-8 repaired (U+FFFD) rather than refused.
std::string json_text(const Json& doc) { return doc.dump(-1, ' ', false, Json::error_handler_t::replace); }

/// The GLB container: header, JSON chunk (padded with spaces), BIN chunk (padded with zeros) if any.
std::string glb_container(const std::string& json, const std::string& bin) {
  ByteSink json_chunk, bin_chunk;
  json_chunk.append(json);
  json_chunk.pad_to_4(' ');
  bin_chunk.append(bin);
  bin_chunk.pad_to_4('\0');
  const std::size_t total = 12 + 8 + json_chunk.size() + (bin.empty() ? 0 : 8 + bin_chunk.size());
  if (total > std::numeric_limits<std::uint32_t>::max()) throw std::length_error("glb: larger than 4 GiB");
  ByteSink out;
  out.put(glb_magic);
  out.put(glb_version);
  out.put(static_cast<std::uint32_t>(total));
  out.put(static_cast<std::uint32_t>(json_chunk.size()));
  out.put(chunk_json);
  out.append(json_chunk.bytes());
  if (!bin.empty()) {
    out.put(static_cast<std::uint32_t>(bin_chunk.size()));
    out.put(chunk_bin);
    out.append(bin_chunk.bytes());
  }
  return out.bytes();
}

} // namespace

GltfObjects scene_objects(const Scene& scene, const std::vector<PlyTriangle>& triangles) {
  GltfObjects out;
  for (const Object& o : scene.objects) out.names.push_back(o.name);
  std::map<int, int> object_of_polygon;
  for (const Polygon& p : scene.polygons) {
    object_of_polygon.emplace(p.number, p.object);
    if (p.material < 0 || static_cast<std::size_t>(p.material) >= scene.materials.size())
      throw std::invalid_argument("glb: polygon " + std::to_string(p.number) + " has no material");
    if (scene.materials[static_cast<std::size_t>(p.material)].is_emitter()) out.emitter_polygons.push_back(p.number);
  }
  std::sort(out.emitter_polygons.begin(), out.emitter_polygons.end()); // a split face's parts share a number
  out.emitter_polygons.erase(std::unique(out.emitter_polygons.begin(), out.emitter_polygons.end()),
                             out.emitter_polygons.end());
  out.triangle_object.reserve(triangles.size());
  for (const PlyTriangle& t : triangles) {
    auto it = object_of_polygon.find(t.polygon);
    if (it == object_of_polygon.end())
      throw std::invalid_argument("glb: triangle of polygon " + std::to_string(t.polygon) +
                                  ", which the scene does not have");
    out.triangle_object.push_back(it->second);
  }
  return out;
}

std::string glb_bytes(const std::vector<PlyVertex>& vertices, const std::vector<PlyTriangle>& triangles,
                      const GltfObjects& objects) {
  check_input(vertices, triangles, objects);
  // Asset and scene; with triangles, the unlit material they all use
  Json doc{{"asset", {{"version", "2.0"}, {"generator", "penumbra"}}},
           {"scene", 0},
           {"scenes", Json::array({Json::object()})}};
  if (triangles.empty()) return glb_container(json_text(doc), {});
  doc["scenes"][0]["extras"] = {{"emitter_polygons", objects.emitter_polygons}};
  doc["extensionsUsed"] = Json::array({"KHR_materials_unlit"});
  doc["materials"] = Json::array({Json{{"name", "unlit vertex colour"},
                                       {"pbrMetallicRoughness", {{"metallicFactor", 0.0}, {"roughnessFactor", 1.0}}},
                                       {"extensions", {{"KHR_materials_unlit", Json::object()}}}}});
  doc["bufferViews"] = Json::array();
  doc["accessors"] = Json::array();
  doc["meshes"] = Json::array();
  doc["nodes"] = Json::array();
  doc["scenes"][0]["nodes"] = Json::array();
  const std::string bin = add_geometry(doc, vertices, triangles, objects);
  return glb_container(json_text(doc), bin);
}

void write_glb(const std::filesystem::path& path, const std::vector<PlyVertex>& vertices,
               const std::vector<PlyTriangle>& triangles, const GltfObjects& objects) {
  const std::string bytes = glb_bytes(vertices, triangles, objects);
  std::error_code ec;
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path(), ec);
  std::ofstream out(path, std::ios::binary);
  if (!out) throw std::runtime_error("cannot write " + path.string());
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out) throw std::runtime_error("error writing " + path.string());
}

} // namespace penumbra
