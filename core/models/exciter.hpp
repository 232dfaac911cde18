// Excitation systems. Each regulates a measured voltage V towards V_ref + dV, where dV is
// the WADC input of the paper (eq. 1d), and gives the field voltage E_fd.
#pragma once

#include <memory>

#include "core/io/case.hpp"

namespace wadc {

class Exciter {
 public:
  virtual ~Exciter() = default;
  virtual int num_states() const = 0;
  // Sets the states for a steady field voltage efd0 at regulated voltage v0; returns V_ref.
  virtual double Initialize(double efd0, double v0, double* states) const = 0;
  virtual double FieldVoltage(const double* states, double v, double v_ref) const = 0;
  virtual void Derivatives(const double* states, double v, double v_ref,
                           double* d_states) const = 0;
};

// The paper's exciter: T_a dE_fd/dt = -E_fd + K_a (V_ref - V); one state, E_fd.
std::unique_ptr<Exciter> MakeFirstOrderExciter(const FirstOrderExciter& p);
// The source data's exciter (DC1, static) or a constant field voltage where it has none.
std::unique_ptr<Exciter> MakeDataExciter(const DataExciter& p);

}  // namespace wadc
