#include <estimation/luenberger_observer.hpp>

#include <stdexcept>
#include <string>

#include <control/pole_placement.hpp>

namespace servoflow::estimation {

LuenbergerObserver::LuenbergerObserver(const systems::StateSpaceModel& discrete_model,
                                       const Eigen::MatrixXd& gain, ObserverForm form)
    : form_(form) {
  const systems::StateSpaceModel m = systems::checked(discrete_model, "LuenbergerObserver");
  const Eigen::Index n = m.a.rows();
  const Eigen::Index p = m.c.rows();
  if (n == 0) throw std::invalid_argument("LuenbergerObserver: the model has no states");
  if (gain.rows() != n || gain.cols() != p || !gain.allFinite()) {
    throw std::invalid_argument("LuenbergerObserver: the gain L is " +
                                std::to_string(gain.rows()) + "x" + std::to_string(gain.cols()) +
                                ", expected " + std::to_string(n) + "x" + std::to_string(p) +
                                " with finite entries");
  }
  a_ = m.a;
  b_ = m.b;
  c_ = m.c;
  d_ = m.d;
  l_ = gain;
  prediction_ = systems::BoundedVector::Zero(n);
  estimate_ = systems::BoundedVector::Zero(n);
  error_ = systems::BoundedVector::Zero(p);
}

bool LuenbergerObserver::step(const Eigen::Ref<const Eigen::VectorXd>& u,
                              const Eigen::Ref<const Eigen::VectorXd>& y) noexcept {
  if (!u.allFinite() || !y.allFinite()) return false;
  error_ = y;
  error_.noalias() -= c_ * prediction_;
  error_.noalias() -= d_ * u;
  if (form_ == ObserverForm::kCurrent) {
    estimate_ = prediction_;
    estimate_.noalias() += l_ * error_;
    prediction_.noalias() = a_ * estimate_;
    prediction_.noalias() += b_ * u;
  } else {
    estimate_ = prediction_;
    prediction_.noalias() = a_ * estimate_;
    prediction_.noalias() += b_ * u;
    prediction_.noalias() += l_ * error_;
  }
  return true;
}

Eigen::MatrixXd observer_gain_by_pole_placement(const Eigen::MatrixXd& a, const Eigen::MatrixXd& c,
                                                const std::vector<std::complex<double>>& poles,
                                                ObserverForm form) {
  if (c.rows() != 1 || c.cols() != a.rows()) {
    throw std::invalid_argument("observer_gain_by_pole_placement: C is " +
                                std::to_string(c.rows()) + "x" + std::to_string(c.cols()) +
                                ", expected 1x" + std::to_string(a.rows()) +
                                " (pole placement here is for a single output)");
  }
  const Eigen::VectorXd ct = form == ObserverForm::kCurrent ? Eigen::VectorXd((c * a).transpose())
                                                             : Eigen::VectorXd(c.transpose());
  try {
    return control::place_poles(a.transpose(), ct, poles);
  } catch (const std::invalid_argument& e) {
    // Restate the dual problem's "controllable" in the observer's terms.
    throw std::invalid_argument(std::string("observer_gain_by_pole_placement (by duality, (A, C") +
                                (form == ObserverForm::kCurrent ? " A" : "") +
                                ") must be observable): " + e.what());
  }
}

}  // namespace servoflow::estimation
