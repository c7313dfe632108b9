#pragma once
// The implicit DAE every railflex integrator solves:
//
//   F(t, y, y') = 0,   y(t0) = y0, y'(t0) = y'0,
//
// with the iteration matrix  J = dF/dy + cj dF/dy'  on a sparse CSC pattern that
// the model declares once (SparsityPattern). All evaluations write into
// caller-provided spans and must not allocate: the solver calls them thousands
// of times per second on systems of 10^4..10^5 unknowns.
//
// Failure protocol for residual(), jacobian(), roots(), explicit_rhs():
//   return false  -> recoverable: the trial state is outside the model's domain
//                    (e.g. a contact point left the profile); a smaller step may fix it;
//   throw         -> fatal: the solver stops and rethrows the exception after the solve.
//
// Nothing here knows about SUNDIALS (see solvers/ for the integrators).

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "model/dae/sparsity.hpp"

namespace railflex::model {

// Kind of each unknown. Differential: y'_i appears in F. Algebraic: it does
// not. AlgebraicIndex2: an algebraic unknown of index 2 (typically a Lagrange
// multiplier of a velocity-level constraint); integrators keep these out of
// the local error test by default, as the index requires (Brenan, Campbell,
// Petzold, Numerical Solution of IVPs in DAEs, SIAM 1996, sec. 3.3).
enum class VariableKind : std::uint8_t { Differential, Algebraic, AlgebraicIndex2 };

// What the integrator does after handle_event().
enum class EventAction : std::uint8_t {
  Continue,      // nothing changed; keep integrating
  Reinitialise,  // the model switched (state, mode or pattern): restart from (y, y')
                 // with a consistent-initial-condition computation
  Stop           // end the solve at the event time
};

class DaeSystem {
 public:
  virtual ~DaeSystem() = default;

  // Number of unknowns n (also the number of residual rows). Fixed for the life of a solve.
  virtual std::size_t size() const = 0;

  // F(t, y, y') -> res (all of length n).
  virtual bool residual(double t, std::span<const double> y, std::span<const double> yp,
                        std::span<double> res) = 0;

  // Pattern of J = dF/dy + cj dF/dy' (n x n). It must contain every entry that
  // can be non-zero for any cj > 0. The reference stays valid until the next
  // pattern_revision() change.
  virtual const SparsityPattern& jacobian_pattern() const = 0;
  // Incremented by the model whenever jacobian_pattern() changes (e.g. a moving
  // contact window); the solver then redoes the symbolic factorisation.
  virtual std::uint64_t pattern_revision() const { return 0; }
  // Called by every solver before it reads jacobian_pattern() for a Jacobian evaluation at
  // (t, y): a model with moving coupling windows may move them here (and bump
  // pattern_revision()). Never called inside a residual evaluation.
  virtual void prepare_jacobian(double /*t*/, std::span<const double> /*y*/) {}

  // Analytic Jacobian: values of J on jacobian_pattern(), in CSC order.
  // If has_jacobian() is false the solver uses a coloured finite-difference one.
  virtual bool has_jacobian() const { return false; }
  virtual bool jacobian(double t, std::span<const double> y, std::span<const double> yp, double cj,
                        std::span<double> values);

  // Kind of every unknown (length n).
  virtual void variable_kinds(std::span<VariableKind> kinds) const = 0;

  // Initial time and guesses for y(t0), y'(t0). They need not be consistent for
  // the algebraic components and the derivatives: integrators offer IDACalcIC-like
  // correction.
  virtual double initial_time() const { return 0.0; }
  virtual void initial_guess(std::span<double> y0, std::span<double> yp0) const = 0;

  // Event (root) functions g(t, y, y'); an event is a sign change of some g_i.
  virtual std::size_t num_roots() const { return 0; }
  virtual bool roots(double t, std::span<const double> y, std::span<const double> yp,
                     std::span<double> g);
  // Called at an event with the located state, which the model may modify.
  // direction[i] is +1 / -1 for a rising / falling g_i, 0 if g_i did not cross.
  virtual EventAction handle_event(double t, std::span<double> y, std::span<double> yp,
                                   std::span<const int> direction);

  // Optional explicit form y' = f(t, y) for ODE integrators (only when every
  // unknown is differential and dF/dy' is invertible).
  //
  // Nested formulation (a DAE with algebraic unknowns y_a that its own equations
  // determine locally, e.g. contact points s from g(t, q, s) = 0): has_explicit_form()
  // true means the integrator integrates the differential unknowns only and, before
  // every explicit_rhs(), calls solve_algebraic(t, y), which solves F_a = 0 for y_a
  // in place with y_d fixed, starting from the y_a it finds there (the last converged
  // values: a warm start). explicit_rhs() then fills ydot for the differential
  // unknowns (entries of algebraic ones are ignored). See docs/solver-comparison.md.
  virtual bool has_explicit_form() const { return false; }
  virtual bool explicit_rhs(double t, std::span<const double> y, std::span<double> ydot);
  // Default: nothing to solve (true); a system with algebraic unknowns and an
  // explicit form must override it.
  virtual bool solve_algebraic(double t, std::span<double> y);

  // Optional second-order layout for Zhai's method and generalized-alpha:
  // y = [q, v, s] with m = num_positions() coordinates q, their velocities v = q'
  // and n - 2m algebraic unknowns s; residual rows in the same blocks, F_q = q' - v,
  // F_v = M v' - f(t, q, v, s), F_s = g(t, q, s) (design.md, "The coupled DAE").
  // 0 (default): no such structure.
  virtual std::size_t num_positions() const { return 0; }

  // Named output channels (names with units, e.g. "x [m]"), sampled by observers.
  virtual std::vector<std::string> output_names() const { return {}; }
  virtual void outputs(double t, std::span<const double> y, std::span<const double> yp,
                       std::span<double> out) const;

  // Name of unknown i, for diagnostics ("y[i]" by default).
  virtual std::string variable_name(std::size_t i) const;
};

// Number of unknowns of each kind.
struct KindCounts {
  std::size_t differential = 0, algebraic = 0, index2 = 0;
};
KindCounts count_kinds(const DaeSystem& system);

}  // namespace railflex::model
