// Stub (the implementation follows): the public API compiles and links.
#include <dbm/control/whole_body_controller.hpp>

#include <stdexcept>

namespace dbm::control {

class WholeBodyController::Impl {
 public:
  Impl(const Model& m, const ControllerSettings& s) : model(m), settings(s) {}
  Model model;
  ControllerSettings settings;
  Stance stance;
  std::vector<ContactLayout> layout;
  std::vector<Level> levels;
  ControlOutput output;
};

WholeBodyController::WholeBodyController(const Model& model, const ControllerSettings& settings)
    : impl_(std::make_unique<Impl>(model, settings)) {}
WholeBodyController::~WholeBodyController() = default;
WholeBodyController::WholeBodyController(WholeBodyController&&) noexcept = default;
WholeBodyController& WholeBodyController::operator=(WholeBodyController&&) noexcept = default;

const Model& WholeBodyController::model() const { return impl_->model; }
const ControllerSettings& WholeBodyController::settings() const { return impl_->settings; }
int WholeBodyController::addContact(const std::string&, const Contact&, const std::optional<Eigen::Matrix3d>&) {
  throw std::logic_error("not implemented yet");
}
void WholeBodyController::removeContact(const std::string&) { throw std::logic_error("not implemented yet"); }
bool WholeBodyController::hasContact(const std::string&) const { return false; }
const std::vector<ContactLayout>& WholeBodyController::layout() const { return impl_->layout; }
const Stance& WholeBodyController::stance() const { return impl_->stance; }
void WholeBodyController::setTasks(const std::vector<Level>&) { throw std::logic_error("not implemented yet"); }
const std::vector<Level>& WholeBodyController::levels() const { return impl_->levels; }
Task& WholeBodyController::task(const std::string&) { throw std::logic_error("not implemented yet"); }
const ControlOutput& WholeBodyController::compute(const Eigen::Ref<const Eigen::VectorXd>&,
                                                  const Eigen::Ref<const Eigen::VectorXd>&) {
  throw std::logic_error("not implemented yet");
}
const ControlOutput& WholeBodyController::output() const { return impl_->output; }
std::vector<HierarchyLevel> WholeBodyController::hierarchy(const Eigen::Ref<const Eigen::VectorXd>&,
                                                           const Eigen::Ref<const Eigen::VectorXd>&) {
  throw std::logic_error("not implemented yet");
}
int WholeBodyController::accelerationSize() const { return impl_->model.nv; }
int WholeBodyController::torqueSize() const { return impl_->model.floating_base ? impl_->model.nv - 6 : impl_->model.nv; }
int WholeBodyController::wrenchSize() const { return impl_->stance.wrenchSize(); }
void WholeBodyController::throwWrongTaskType(const std::string& name) {
  throw std::invalid_argument("task '" + name + "' has another type");
}

}  // namespace dbm::control
