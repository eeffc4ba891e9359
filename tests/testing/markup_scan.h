// Reading the SVG and HTML the reports write, for tests: elements by how their tag starts, their
// attributes and their text. Plain string search, no std::regex (GCC 12 warns inside <regex>
// under the sanitizers, and the tests build with -Werror).
#pragma once

#include <map>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace cleanmap::testing {

struct Element {
  std::string tag;   // "<...>", whole
  std::string text;  // up to the next '<'
  size_t end = 0;    // just past the tag
};

// Every element whose tag starts with `opening` (e.g. `<text class="tick-x"`), in order, from
// `from` on.
inline std::vector<Element> Elements(const std::string& markup, const std::string& opening,
                                     size_t from = 0) {
  std::vector<Element> out;
  for (size_t at = markup.find(opening, from); at != std::string::npos;
       at = markup.find(opening, at + 1)) {
    const size_t close = markup.find('>', at);
    if (close == std::string::npos) break;
    const size_t next = markup.find('<', close);
    out.push_back(
        {markup.substr(at, close + 1 - at),
         markup.substr(close + 1, (next == std::string::npos ? markup.size() : next) - close - 1),
         close + 1});
  }
  return out;
}

// The value of attribute `name` in `tag`, or "".
inline std::string Attribute(const std::string& tag, const std::string& name) {
  const std::string key = " " + name + "=\"";
  const size_t at = tag.find(key);
  if (at == std::string::npos) return "";
  const size_t begin = at + key.size();
  return tag.substr(begin, tag.find('"', begin) - begin);
}

// Every `<text class="CLS" x=".." y="..">LABEL</text>`: label -> (x, y).
inline std::map<std::string, std::pair<double, double>> TextLabels(const std::string& svg,
                                                                   const std::string& cls) {
  std::map<std::string, std::pair<double, double>> out;
  for (const Element& e : Elements(svg, "<text class=\"" + cls + "\"")) {
    out.emplace(e.text,
                std::pair{std::stod(Attribute(e.tag, "x")), std::stod(Attribute(e.tag, "y"))});
  }
  return out;
}

struct SpotMarker {
  double x = 0, y = 0;  // its dot, `<circle class="at">`
  std::string label;    // the first text inside the group
};

// Every `<g class="spot" data-spot="N">` marker: N -> its dot and label.
inline std::map<int, SpotMarker> SpotMarkers(const std::string& svg) {
  std::map<int, SpotMarker> out;
  for (const Element& group : Elements(svg, "<g class=\"spot\"")) {
    const size_t group_end = svg.find("</g>", group.end);
    const auto dots = Elements(svg, "<circle class=\"at\"", group.end);
    const auto texts = Elements(svg, "<text", group.end);
    if (dots.empty() || dots.front().end > group_end) continue;
    SpotMarker m{std::stod(Attribute(dots.front().tag, "cx")),
                 std::stod(Attribute(dots.front().tag, "cy")), ""};
    if (!texts.empty() && texts.front().end < group_end) m.label = texts.front().text;
    out[std::stoi(Attribute(group.tag, "data-spot"))] = m;
  }
  return out;
}

}  // namespace cleanmap::testing
