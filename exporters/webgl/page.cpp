// The page and its results (page.h).

#include "exporters/webgl/page.h"

#include "core/error.h"

#include <nlohmann/json.hpp>

#include <cctype>
#include <cstring>

namespace adsx {

extern const char* const webgl_page_script;  // page.js (page_script.cpp.in)

namespace {

using json = nlohmann::ordered_json;

std::string base64_decode(const std::string& text) {
  static const std::string alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve(text.size() / 4 * 3);
  unsigned bits = 0;
  int count = 0;
  for (char c : text) {
    if (c == '=') break;
    const std::size_t v = alphabet.find(c);
    if (v == std::string::npos) throw ExternalError("bad output: the page's result is not base64");
    bits = (bits << 6) | static_cast<unsigned>(v);
    count += 6;
    if (count >= 8) {
      count -= 8;
      out.push_back(static_cast<char>((bits >> count) & 0xFF));
    }
  }
  return out;
}

// The text of the element with `id` in the DOM dump, or "" with found = false.
std::string element_text(const std::string& dom, const std::string& id, bool& found) {
  const std::size_t at = dom.find("id=\"" + id + "\"");
  found = at != std::string::npos;
  if (!found) return "";
  const std::size_t open = dom.find('>', at), close = dom.find("</pre>", at);
  if (open == std::string::npos || close == std::string::npos || close < open) {
    found = false;
    return "";
  }
  return dom.substr(open + 1, close - open - 1);
}

// page.js's packing: a bit mask of the pixels with any value, then their 16 floats each.
std::vector<float> unpack(const std::string& bytes, int width, int height) {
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

}  // namespace

std::string glsl_es(const std::string& source) {
  const std::string desktop = "#version 450 core\n";
  if (source.compare(0, desktop.size(), desktop) != 0) return source;  // not one of adsx's own
  return "#version 300 es\nprecision highp float;\nprecision highp int;\n" + source.substr(desktop.size());
}

std::string page_job(const GlJobFiles& files, const std::string& vertex_source, const std::string& fragment_source) {
  json job = json::parse(files.job);
  job["obj"] = files.mesh;
  job["vertex"] = vertex_source;
  job["fragment"] = fragment_source;
  return job.dump();
}

std::string webgl_page(const std::vector<std::string>& jobs) {
  std::string data = "[";
  for (std::size_t i = 0; i < jobs.size(); ++i) data += (i ? "," : "") + jobs[i];
  data += "]";
  // "</" would end the script element; JSON reads "<\/" as the same two characters.
  for (std::size_t at = 0; (at = data.find("</", at)) != std::string::npos; at += 3) data.replace(at, 2, "<\\/");
  return "<!doctype html>\n<html><head><meta charset=\"utf-8\"><title>adsx webgl</title></head><body>\n"
         "<script id=\"adsx-jobs\" type=\"application/json\">" + data + "</script>\n<script>\n" +
         webgl_page_script + "</script>\n</body></html>\n";
}

std::string user_page(const std::string& html, const std::string& folder, const std::vector<std::string>& calls) {
  std::string data = "{\"user_page\":true,\"calls\":[";
  for (std::size_t i = 0; i < calls.size(); ++i) data += (i ? "," : "") + calls[i];
  data += "]}";
  for (std::size_t at = 0; (at = data.find("</", at)) != std::string::npos; at += 3) data.replace(at, 2, "<\\/");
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

PageResult page_result(const std::string& dom, std::size_t index, int width, int height) {
  PageResult r;
  const std::string text = element_text(dom, "adsx-out-" + std::to_string(index), r.found);
  if (!r.found) return r;
  const std::size_t space = text.find(' ');
  if (space == std::string::npos) throw ExternalError("bad output: the page's result has no status");
  try {
    const json status = json::parse(base64_decode(text.substr(0, space)));
    r.outcome = status.at("outcome").get<std::string>();
    r.message = status.at("message").get<std::string>();
    if (status.contains("seconds"))
      for (const auto& [phase, s] : status["seconds"].items()) r.seconds.emplace_back(phase, s.get<double>());
  } catch (const json::exception& e) {
    throw ExternalError(std::string("bad output: the page's status is unreadable: ") + e.what());
  }
  if (r.outcome != "ok") return r;
  r.targets = unpack(base64_decode(text.substr(space + 1)), width, height);
  return r;
}

std::string page_renderer(const std::string& dom) {
  bool found = false;
  return element_text(dom, "adsx-renderer", found);
}

}  // namespace adsx
