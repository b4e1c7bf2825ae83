// The page and its results (page.h).

#include "exporters/webgl/page.h"

#include "core/error.h"

#include <nlohmann/json.hpp>

#include <cctype>
#include <cstdlib>
#include <map>
#include <sstream>
#include <cstdint>
#include <cstring>

namespace adsx {

extern const char* const webgl_page_script;  // page.js (page_script.cpp.in)

namespace {

using json = nlohmann::ordered_json;

// The reader of page.js's results: each read checks that the bytes are there.
class ResultReader {
 public:
  explicit ResultReader(const std::string& bytes) : bytes_(bytes) {}
  std::uint32_t u32() {
    const std::string b = take(4);
    return static_cast<std::uint32_t>(static_cast<unsigned char>(b[0])) |
           static_cast<std::uint32_t>(static_cast<unsigned char>(b[1])) << 8 |
           static_cast<std::uint32_t>(static_cast<unsigned char>(b[2])) << 16 |
           static_cast<std::uint32_t>(static_cast<unsigned char>(b[3])) << 24;
  }
  std::string block() { return take(u32()); }
  std::string take(std::size_t n) {
    if (bytes_.size() - at_ < n) throw ExternalError("bad output: the page's results are truncated");
    at_ += n;
    return bytes_.substr(at_ - n, n);
  }
  bool at_end() const { return at_ == bytes_.size(); }

 private:
  const std::string& bytes_;
  std::size_t at_ = 0;
};

std::string base64(const std::string& bytes) {
  static const char* alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const std::size_t n = bytes.size() - i;
    std::uint32_t v = static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[i])) << 16;
    if (n > 1) v |= static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[i + 1])) << 8;
    if (n > 2) v |= static_cast<unsigned char>(bytes[i + 2]);
    out += alphabet[(v >> 18) & 63];
    out += alphabet[(v >> 12) & 63];
    out += n > 1 ? alphabet[(v >> 6) & 63] : '=';
    out += n > 2 ? alphabet[v & 63] : '=';
  }
  return out;
}

template <typename T>
void append_raw(std::string& bytes, T value) {
  bytes.append(reinterpret_cast<const char*>(&value), sizeof value);  // little-endian, as typed arrays on x86 and ARM
}

}  // namespace

json mesh_json(const std::string& obj) {
  std::string positions, normals;
  std::map<std::string, std::string> groups;  // name → u32 vertex indices, 0-based
  std::string* group = nullptr;
  std::istringstream in(obj);
  for (std::string line; std::getline(in, line);) {
    const char* c = line.c_str();
    char* end = nullptr;
    if (line.rfind("v ", 0) == 0 || line.rfind("vn ", 0) == 0) {
      std::string& out = line[1] == 'n' ? normals : positions;
      c += line[1] == 'n' ? 3 : 2;
      for (int k = 0; k < 3; ++k, c = end) append_raw(out, std::strtof(c, &end));  // exact: the OBJ's floats
    } else if (line.rfind("g ", 0) == 0) {
      group = &groups[line.substr(2)];
    } else if (line.rfind("f ", 0) == 0) {
      if (!group) throw InputError("webgl: the mesh has a face before its first group");
      c += 2;
      for (int k = 0; k < 3; ++k) {  // "a//a": the position's index is the normal's
        append_raw(*group, static_cast<std::uint32_t>(std::strtoul(c, &end, 10) - 1));
        c = std::strchr(end, ' ');
        if (!c && k < 2) throw InputError("webgl: a face of the mesh has fewer than three corners");
      }
    }
  }
  json mesh = {{"positions", base64(positions)}, {"normals", base64(normals)}, {"groups", json::object()}};
  for (const auto& [name, indices] : groups) mesh["groups"][name] = base64(indices);
  return mesh;
}

// page.js's packing: a bit mask of the pixels with any value, then their 16 floats each.
std::vector<float> unpack_targets(const std::string& bytes, int width, int height) {
  const std::size_t pixels = static_cast<std::size_t>(width) * height, plane = pixels * 4;
  const std::size_t mask = (pixels + 7) / 8;
  if (bytes.size() < mask) throw ExternalError("bad output: the page's pixels are truncated");
  std::vector<float> targets(4 * plane, 0.0f);
  std::size_t at = mask;
  for (std::size_t p = 0; p < pixels; ++p) {
    if (!(static_cast<unsigned char>(bytes[p >> 3]) & (1u << (p & 7)))) continue;
    if (bytes.size() < at + 16 * sizeof(float)) throw ExternalError("bad output: the page's pixels are truncated");
    for (std::size_t k = 0; k < 4; ++k, at += 4 * sizeof(float))
      std::memcpy(&targets[k * plane + 4 * p], bytes.data() + at, 4 * sizeof(float));
  }
  if (at != bytes.size()) throw ExternalError("bad output: the page's pixels do not match the image's size");
  return targets;
}

std::string glsl_es(const std::string& source) {
  const std::string desktop = "#version 450 core\n";
  if (source.compare(0, desktop.size(), desktop) != 0) return source;  // not one of adsx's own
  return "#version 300 es\nprecision highp float;\nprecision highp int;\n" + source.substr(desktop.size());
}

PageJob page_job(const GlJobFiles& files, const std::string& vertex_source, const std::string& fragment_source) {
  json job = json::parse(files.job);
  job.erase("mesh");  // the OBJ's file name: webgl_page gives the index of its mesh
  job["vertex"] = vertex_source;
  job["fragment"] = fragment_source;
  return {job.dump(), mesh_json(files.mesh).dump()};
}

namespace {

// "</" would end the script element; JSON reads "<\/" as the same two characters.
void escape_script_end(std::string& data) {
  for (std::size_t at = 0; (at = data.find("</", at)) != std::string::npos; at += 3) data.replace(at, 2, "<\\/");
}

}  // namespace

std::string webgl_page(const std::vector<PageJob>& jobs) {
  std::map<std::string, std::size_t> mesh_index;
  std::string meshes, data;
  for (const PageJob& j : jobs) {
    const auto [it, added] = mesh_index.try_emplace(j.mesh, mesh_index.size());
    if (added) meshes += (meshes.empty() ? "" : ",") + j.mesh;
    std::string job = j.job;
    const std::size_t end = job.find_last_of('}');
    if (end == std::string::npos) throw InputError("webgl: a page job is not a JSON object");
    job.insert(end, std::string(job.size() > 2 ? "," : "") + "\"mesh\":" + std::to_string(it->second));
    data += (data.empty() ? "" : ",") + job;
  }
  data = "{\"meshes\":[" + meshes + "],\"jobs\":[" + data + "]}";
  escape_script_end(data);
  return "<!doctype html>\n<html><head><meta charset=\"utf-8\"><title>adsx webgl</title></head><body>\n"
         "<script id=\"adsx-jobs\" type=\"application/json\">" + data + "</script>\n<script>\n" +
         webgl_page_script + "</script>\n</body></html>\n";
}

std::string user_page(const std::string& html, const std::string& folder, const std::vector<std::string>& calls) {
  std::string data = "{\"user_page\":true,\"calls\":[";
  for (std::size_t i = 0; i < calls.size(); ++i) data += (i ? "," : "") + calls[i];
  data += "]}";
  escape_script_end(data);
  std::string page = html;
  const std::string base = "<base href=\"file://" + folder + "/\">";
  std::string lower = page;
  for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  const std::size_t head = lower.find("<head>");
  if (head != std::string::npos) page.insert(head + 6, base);
  else page.insert(0, base);
  const std::string tail = "<script id=\"adsx-jobs\" type=\"application/json\">" + data + "</script>\n<script>\n" +
                           webgl_page_script + "</script>\n";
  lower = page;
  for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  const std::size_t body = lower.rfind("</body>");
  page.insert(body == std::string::npos ? page.size() : body, tail);
  return page;
}

PageResults read_page_results(const std::string& bytes) {
  ResultReader in(bytes);
  if (in.take(4) != "ADSX") throw ExternalError("bad output: the page's results do not start with ADSX");
  PageResults out;
  out.results.resize(in.u32());
  out.renderer = in.block();
  for (PageResult& r : out.results) {
    try {
      const json status = json::parse(in.block());
      r.outcome = status.at("outcome").get<std::string>();
      r.message = status.at("message").get<std::string>();
      if (status.contains("seconds"))
        for (const auto& [phase, s] : status["seconds"].items()) r.seconds.emplace_back(phase, s.get<double>());
    } catch (const json::exception& e) {
      throw ExternalError(std::string("bad output: the page's status is unreadable: ") + e.what());
    }
    r.packed = in.block();
  }
  if (!in.at_end()) throw ExternalError("bad output: bytes after the page's last result");
  return out;
}

}  // namespace adsx
