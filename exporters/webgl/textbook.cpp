// The WebGL textbook's uniform names (textbook.h).

#include "exporters/webgl/textbook.h"

#include "core/error.h"

#include <nlohmann/json.hpp>

#include <map>

namespace adsx {

namespace {

using json = nlohmann::ordered_json;

std::map<std::string, json> values(const json& uniforms) {
  std::map<std::string, json> m;
  for (const json& u : uniforms) m[u.at("name").get<std::string>()] = u.at("value");
  return m;
}

json uniform(const std::string& name, const std::string& type, const json& value) {
  return {{"name", name}, {"type", type}, {"value", value}};
}

// a × b per component, A = 1.
json product(const json& a, const json& b) {
  json p = json::array();
  for (int k = 0; k < 3; ++k) p.push_back(static_cast<double>(a.at(k).get<float>() * b.at(k).get<float>()));
  p.push_back(1.0);
  return p;
}

json upper_3x3(const json& m4) {
  json m = json::array();
  for (int col = 0; col < 3; ++col)
    for (int row = 0; row < 3; ++row) m.push_back(m4.at(col * 4 + row));
  return m;
}

}  // namespace

std::string webgl_textbook_job(const std::string& desktop_job) {
  json job = json::parse(desktop_job);
  const std::map<std::string, json> global = values(job.at("uniforms"));
  const json ambient = global.at("globalAmbient"), diffuse = global.at("light.diffuse"),
             specular = global.at("light.specular"), position = global.at("light.position");
  job["uniforms"].push_back(
      uniform("lightPosition", "vec4", {position.at(0), position.at(1), position.at(2), 1.0}));
  for (json& object : job.at("objects")) {
    const std::map<std::string, json> own = values(object.at("uniforms"));
    json& u = object["uniforms"];
    u.push_back(uniform("modelViewMatrix", "mat4", own.at("mv_matrix")));
    u.push_back(uniform("normalMatrix", "mat3", upper_3x3(own.at("norm_matrix"))));
    u.push_back(uniform("ambientProduct", "vec4", product(ambient, own.at("material.ambient"))));
    u.push_back(uniform("diffuseProduct", "vec4", product(diffuse, own.at("material.diffuse"))));
    u.push_back(uniform("specularProduct", "vec4", product(specular, own.at("material.specular"))));
    u.push_back(uniform("shininess", "float", own.at("material.shininess")));
  }
  // Each term alone (combined, ambient, diffuse, specular): the other products zeroed.
  const json black = {0.0, 0.0, 0.0, 1.0};
  const auto zero = [&](const char* a, const char* b) {
    return json::array({uniform(a, "vec4", black), uniform(b, "vec4", black)});
  };
  job["output_uniforms"] = {json::array(), zero("diffuseProduct", "specularProduct"),
                            zero("ambientProduct", "specularProduct"), zero("ambientProduct", "diffuseProduct")};
  job["projection_uniform"] = "projectionMatrix";
  return job.dump();
}

}  // namespace adsx
