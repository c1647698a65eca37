// ContactPlan as JSON: written by hand (a few arrays and strings), so no JSON library is needed.
#include <dbm/planning/contact_planner.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "../common/validate.hpp"

namespace dbm::planning {

namespace {

class JsonWriter {
 public:
  std::string str() const { return out_.str(); }

  // Values: each one ends the need to separate (keys and items add the commas).
  void number(double v) {
    fresh_ = false;
    if (!std::isfinite(v)) {
      out_ << "null";  // JSON has no infinity or NaN
      return;
    }
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.17g", v);
    out_ << buffer;
  }
  void string(const std::string& s) {
    fresh_ = false;
    out_ << '"';
    for (char c : s) {
      switch (c) {
        case '"': out_ << "\\\""; break;
        case '\\': out_ << "\\\\"; break;
        case '\n': out_ << "\\n"; break;
        case '\t': out_ << "\\t"; break;
        default:
          if (static_cast<unsigned char>(c) < 0x20) {
            char buffer[8];
            std::snprintf(buffer, sizeof buffer, "\\u%04x", c);
            out_ << buffer;
          } else {
            out_ << c;
          }
      }
    }
    out_ << '"';
  }
  template <class Derived>
  void vector(const Eigen::DenseBase<Derived>& v) {
    out_ << '[';
    for (Eigen::Index i = 0; i < v.size(); ++i) {
      if (i) out_ << ", ";
      number(v.derived().coeff(i));
    }
    out_ << ']';
    fresh_ = false;
  }
  template <class Derived>
  void matrix(const Eigen::DenseBase<Derived>& m) {  // rows
    out_ << '[';
    for (Eigen::Index i = 0; i < m.rows(); ++i) {
      if (i) out_ << ", ";
      vector(m.row(i));
    }
    out_ << ']';
    fresh_ = false;
  }
  void key(const char* k) {
    separate();
    string(k);
    out_ << ": ";
    fresh_ = true;
  }
  void open(char c) {
    separate();
    out_ << c;
    fresh_ = true;
  }
  void close(char c) {
    out_ << c;
    fresh_ = false;
  }
  // The next value inside an array (objects' values follow their key).
  void item() { separate(); }
  std::ostringstream& raw() {
    fresh_ = false;
    return out_;
  }

 private:
  void separate() {
    if (!fresh_) out_ << ", ";
    fresh_ = false;
  }
  std::ostringstream out_;
  bool fresh_ = true;
};

void writeTarget(JsonWriter& j, const ContactTarget& t) {
  j.open('{');
  j.key("site");
  j.string(t.site);
  j.key("kind");
  j.string(toString(t.contact.kind()));
  j.key("mu");
  j.number(t.contact.cone().mu());
  j.key("faces");
  j.raw() << t.contact.cone().faces();
  j.key("rotation");
  j.matrix(t.rotation);
  j.key("position");
  j.vector(t.position);
  j.key("vertices");
  j.matrix(t.contact.vertices());
  j.close('}');
}

}  // namespace

std::string ContactPlan::toJson() const {
  JsonWriter j;
  j.open('{');
  j.key("complete");
  j.raw() << (complete ? "true" : "false");
  j.key("reason");
  j.string(reason);
  j.key("plan_time");
  j.number(plan_time);
  j.key("cycle");
  j.open('[');
  for (const std::string& c : cycle) {
    j.item();
    j.string(c);
  }
  j.close(']');
  j.key("start");
  j.open('[');
  for (const ContactTarget& t : start) writeTarget(j, t);
  j.close(']');
  j.key("start_q");
  j.vector(start_q);
  j.key("steps");
  j.open('[');
  for (const PlanStep& s : steps) {
    j.open('{');
    j.key("limb");
    j.string(s.limb);
    j.key("surface");
    j.string(s.surface);
    j.key("target");
    writeTarget(j, s.target);
    j.key("q");
    j.vector(s.q);
    j.key("com");
    j.vector(s.posture.com);
    j.key("margin_before");
    j.number(s.margin_before);
    j.key("margin_after");
    j.number(s.posture.margin);
    j.key("reordered");
    j.raw() << (s.reordered ? "true" : "false");
    j.key("reason");
    j.string(s.reason);
    j.key("posture");
    j.open('{');
    j.key("status");
    j.string(s.posture.status);
    j.key("iterations");
    j.raw() << s.posture.iterations;
    j.key("solve_time");
    j.number(s.posture.solve_time);
    j.key("wrenches");
    j.vector(s.posture.wrenches);
    j.key("torques");
    j.vector(s.posture.torques);
    j.close('}');
    j.close('}');
  }
  j.close(']');
  j.close('}');
  return j.str();
}

void ContactPlan::toJson(const std::string& path) const {
  std::ofstream file(path);
  if (!file) dbm::detail::fail("cannot write the plan to '" + path + "'");
  file << toJson() << '\n';
  if (!file) dbm::detail::fail("cannot write the plan to '" + path + "'");
}

}  // namespace dbm::planning
