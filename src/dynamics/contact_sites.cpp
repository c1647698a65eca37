// A deliberately small scanner for the <dbm_contact .../> elements: they are ours, always
// self-closing and attribute-only, so a full XML parser is not needed here.
#include "contact_sites.hpp"

#include <sstream>

#include "../common/validate.hpp"

namespace dbm::detail {
namespace {

std::string attribute(const std::string& element, const std::string& key, const std::string& source) {
  const std::string needle = " " + key + "=\"";
  const auto start = element.find(needle);
  if (start == std::string::npos)
    fail("invalid URDF " + source + ": <dbm_contact> element without a '" + key + "' attribute: " + element);
  const auto value_start = start + needle.size();
  const auto end = element.find('"', value_start);
  if (end == std::string::npos) fail("invalid URDF " + source + ": unterminated '" + key + "' attribute in " + element);
  return element.substr(value_start, end - value_start);
}

MatrixX2d parseVertices(const std::string& text, const std::string& site, const std::string& source) {
  std::vector<double> values;
  std::vector<std::size_t> counts;
  std::istringstream rows(text);
  std::string row;
  while (std::getline(rows, row, ';')) {
    std::istringstream numbers(row);
    double x = 0.0;
    std::size_t count = 0;
    while (numbers >> x) {
      values.push_back(x);
      ++count;
    }
    if (!numbers.eof())
      fail("invalid URDF " + source + ": contact site '" + site + "' has a vertex that is not a number: '" + row + "'");
    if (count != 0) counts.push_back(count);
  }
  if (counts.empty()) fail("invalid URDF " + source + ": contact site '" + site + "' has no vertices");
  for (auto c : counts)
    if (c != 2)
      fail("invalid URDF " + source + ": contact site '" + site + "' needs 'x y' pairs separated by ';', got '" + text +
           "'");
  MatrixX2d vertices(static_cast<Eigen::Index>(counts.size()), 2);
  for (Eigen::Index i = 0; i < vertices.rows(); ++i) {
    vertices(i, 0) = values[2 * i];
    vertices(i, 1) = values[2 * i + 1];
  }
  requireFinite(vertices, ("vertices of contact site '" + site + "'").c_str());
  return vertices;
}

}  // namespace

std::vector<ContactSite> parseContactSites(const std::string& xml, const std::string& source) {
  std::vector<ContactSite> sites;
  std::size_t position = 0;
  const std::string tag = "<dbm_contact";
  while ((position = xml.find(tag, position)) != std::string::npos) {
    // Skip occurrences inside comments: the element must not be preceded by an open "<!--".
    const auto comment_open = xml.rfind("<!--", position);
    const auto comment_close = xml.rfind("-->", position);
    const bool in_comment = comment_open != std::string::npos &&
                            (comment_close == std::string::npos || comment_close < comment_open);
    const auto end = xml.find("/>", position);
    if (end == std::string::npos) fail("invalid URDF " + source + ": <dbm_contact> element is not closed with '/>'");
    if (!in_comment) {
      const std::string element = xml.substr(position, end - position);
      ContactSite site;
      site.name = attribute(element, "name", source);
      site.frame = attribute(element, "frame", source);
      site.vertices = parseVertices(attribute(element, "vertices", source), site.name, source);
      sites.push_back(std::move(site));
    }
    position = end;
  }
  return sites;
}

}  // namespace dbm::detail
