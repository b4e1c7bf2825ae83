#pragma once
// The lighting components of the canonical image (image/image.h): each a fixed set of
// channel names. Backends say per component what they can render
// (exporters/common/backend.h); compare judges per component (compare/compare.h).

#include <string>
#include <vector>

namespace adsx {

enum class Component { ambient, diffuse, specular, combined, coverage };

// ambient, diffuse, specular, combined, coverage: the order of reports and tables.
const std::vector<Component>& all_components();
const char* component_name(Component component);
// Throws InputError naming `context` when `name` is not a component.
Component component_from_name(const std::string& name, const std::string& context);
// ambient → ambient.R/G/B, diffuse → …, combined → R G B, coverage → A.
const std::vector<std::string>& component_channels(Component component);

}  // namespace adsx
