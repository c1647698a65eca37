// A light scan of the element structure (comments blanked out first). It looks only at <link>,
// <inertial>, <mass>, <joint>, <parent> and <child> tags; urdfdom still does the real parsing.
#include "urdf_prescan.hpp"

#include <cctype>
#include <map>
#include <set>
#include <vector>

#include "../common/validate.hpp"

namespace dbm::detail {
namespace {

std::string withoutComments(std::string xml) {
  std::size_t start = 0;
  while ((start = xml.find("<!--", start)) != std::string::npos) {
    std::size_t end = xml.find("-->", start);
    end = end == std::string::npos ? xml.size() : end + 3;
    for (std::size_t i = start; i < end; ++i)
      if (xml[i] != '\n') xml[i] = ' ';
    start = end;
  }
  return xml;
}

// Value of attribute `key` inside the tag starting at `tag_start`, or "" if absent.
std::string attributeOf(const std::string& xml, std::size_t tag_start, const std::string& key) {
  const std::size_t tag_end = xml.find('>', tag_start);
  const std::string tag = xml.substr(tag_start, tag_end == std::string::npos ? std::string::npos : tag_end - tag_start);
  for (const char quote : {'"', '\''}) {
    const std::string needle = key + "=" + quote;
    std::size_t at = tag.find(needle);
    while (at != std::string::npos && at > 0 && !std::isspace(static_cast<unsigned char>(tag[at - 1])))
      at = tag.find(needle, at + 1);
    if (at == std::string::npos) continue;
    const std::size_t value_start = at + needle.size();
    const std::size_t value_end = tag.find(quote, value_start);
    if (value_end != std::string::npos) return tag.substr(value_start, value_end - value_start);
  }
  return "";
}

// Start positions of every `<name` tag (followed by a space, '/' or '>').
std::vector<std::size_t> tags(const std::string& xml, const std::string& name, std::size_t from = 0,
                              std::size_t to = std::string::npos) {
  std::vector<std::size_t> found;
  const std::string open = "<" + name;
  for (std::size_t at = xml.find(open, from); at != std::string::npos && at < to; at = xml.find(open, at + 1)) {
    const char next = at + open.size() < xml.size() ? xml[at + open.size()] : '>';
    if (std::isspace(static_cast<unsigned char>(next)) || next == '/' || next == '>') found.push_back(at);
  }
  return found;
}

// End of the element whose start tag is at `start` (past "/>" or the closing tag).
std::size_t elementEnd(const std::string& xml, std::size_t start, const std::string& name) {
  const std::size_t tag_end = xml.find('>', start);
  if (tag_end == std::string::npos) return xml.size();
  if (xml[tag_end - 1] == '/') return tag_end + 1;
  const std::size_t close = xml.find("</" + name, tag_end);
  return close == std::string::npos ? xml.size() : close;
}

}  // namespace

void prescanUrdf(const std::string& raw, const std::string& source) {
  const std::string xml = withoutComments(raw);
  for (const std::size_t link : tags(xml, "link")) {
    const std::size_t end = elementEnd(xml, link, "link");
    for (const std::size_t inertial : tags(xml, "inertial", link, end)) {
      const std::size_t inertial_end = elementEnd(xml, inertial, "inertial");
      if (tags(xml, "mass", inertial, inertial_end).empty())
        fail("invalid URDF " + source + ": link '" + attributeOf(xml, link, "name") +
             "' has an <inertial> without <mass>");
    }
  }
  // child link -> (parent link, joint): a second entry for one child means a loop or two parents.
  std::map<std::string, std::pair<std::string, std::string>> parent_of;
  for (const std::size_t joint : tags(xml, "joint")) {
    const std::size_t end = elementEnd(xml, joint, "joint");
    const auto parents = tags(xml, "parent", joint, end), children = tags(xml, "child", joint, end);
    if (parents.empty() || children.empty()) continue;  // transmissions etc.; urdfdom judges the rest
    const std::string name = attributeOf(xml, joint, "name");
    const std::string parent = attributeOf(xml, parents.front(), "link");
    const std::string child = attributeOf(xml, children.front(), "link");
    if (parent.empty() || child.empty()) continue;
    const auto previous = parent_of.find(child);
    if (previous != parent_of.end())
      fail("invalid URDF " + source + ": link '" + child + "' is the child of two joints ('" + previous->second.second +
           "' and '" + name + "'); URDF needs a tree");
    parent_of[child] = {parent, name};
  }
  for (const auto& entry : parent_of) {
    std::set<std::string> seen{entry.first};
    std::string link = entry.first;
    for (auto up = parent_of.find(link); up != parent_of.end(); up = parent_of.find(link)) {
      link = up->second.first;
      if (!seen.insert(link).second)
        fail("invalid URDF " + source + ": joint '" + up->second.second + "' closes a kinematic loop through link '" +
             link + "'");
    }
  }
}

}  // namespace dbm::detail
