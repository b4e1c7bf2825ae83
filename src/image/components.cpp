#include "image/components.h"

#include "core/error.h"

namespace adsx {

const std::vector<Component>& all_components() {
  static const std::vector<Component> list = {Component::ambient, Component::diffuse,
                                              Component::specular, Component::combined,
                                              Component::coverage};
  return list;
}

const char* component_name(Component component) {
  static const char* names[] = {"ambient", "diffuse", "specular", "combined", "coverage"};
  return names[static_cast<int>(component)];
}

Component component_from_name(const std::string& name, const std::string& context) {
  for (Component c : all_components())
    if (name == component_name(c)) return c;
  throw InputError(context + ": unknown component \"" + name +
                   "\", expected ambient, diffuse, specular, combined or coverage");
}

const std::vector<std::string>& component_channels(Component component) {
  static const std::vector<std::string> channels[] = {
      {"ambient.R", "ambient.G", "ambient.B"},
      {"diffuse.R", "diffuse.G", "diffuse.B"},
      {"specular.R", "specular.G", "specular.B"},
      {"R", "G", "B"},
      {"A"}};
  return channels[static_cast<int>(component)];
}

}  // namespace adsx
