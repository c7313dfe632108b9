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
// Public front, protected implementation (the split Drake draws between Calc... and
// DoCalc...): solvers and drivers call the public, non-virtual evaluations (residual(),
// jacobian(), roots(), ...), which check the span sizes against size(), num_roots() and the
// pattern once per call (a wrong size is a programming error: std::invalid_argument) and then
// call the model's protected do_...() overrides. Descriptive queries (size(), the pattern,
// variable names, channel names and units, figures) are plain virtual functions.
//
// Failure protocol of the evaluations residual(), jacobian(), explicit_rhs(),
// solve_algebraic():
//   return false  -> recoverable: the trial state is outside the model's domain
//                    (e.g. a contact point left the profile); a smaller step may fix it;
//   throw         -> fatal: the solver stops and rethrows the exception after the solve.
// roots() and outputs() are evaluated at accepted states only, where no smaller step can
// help: roots() returning false is fatal (the solver reports it as an IntegrationError with
// flag "ROOT_FUNCTION_FAILED"); outputs() writes NaN for a channel it cannot evaluate.
// Solvers convert an exception thrown inside a C callback in one place
// (solvers/callback_guard.hpp) and rethrow it after the solve.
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
  Restart,       // the model moved (y, y') to an equivalent state that satisfies F = 0 (e.g. a
                 // track window's shift): restart from them as they are, no IC computation
  Stop           // end the solve at the event time
};

// A named figure of the model for a run's summary (sizes, counters, static-solve residual):
// the dots of the name nest JSON objects ("contact.fold_jumps" -> {"contact": {...}}).
struct ModelFigure {
  std::string name;
  double value = 0.0;
  bool integer = false;  // written as a JSON integer
};

class DaeSystem {
 public:
  virtual ~DaeSystem() = default;

  // ---- Description -------------------------------------------------------------------------
  // Number of unknowns n (also the number of residual rows). Fixed for the life of a solve.
  virtual std::size_t size() const = 0;

  // Pattern of J = dF/dy + cj dF/dy' (n x n). It must contain every entry that
  // can be non-zero for any cj > 0. The reference stays valid until the next
  // pattern_revision() change.
  virtual const SparsityPattern& jacobian_pattern() const = 0;
  // Incremented by the model whenever jacobian_pattern() changes (e.g. a moving
  // contact window); the solver then redoes the symbolic factorisation.
  virtual std::uint64_t pattern_revision() const { return 0; }
  // Analytic Jacobian available (jacobian()); otherwise solvers use a coloured FD one.
  virtual bool has_jacobian() const { return false; }

  // Event (root) functions g(t, y, y'); an event is a sign change of some g_i.
  virtual std::size_t num_roots() const { return 0; }

  // Optional explicit form (see explicit_rhs()).
  virtual bool has_explicit_form() const { return false; }

  // Second-order layout y = [q, v, s]: m = second_order_positions() coordinates q, their
  // velocities v = q' and n - 2m algebraic unknowns s, with the first m residual rows
  // F_q = q' - v (design: "The coupled DAE"). 0 (default): no such structure. The layout alone
  // lets IDA eliminate the F_q rows from its linear solves (solvers/reduced_klu.hpp).
  virtual std::size_t second_order_positions() const { return 0; }
  // Whether the fixed-step second-order methods (Zhai, generalized-alpha, Newmark) may
  // integrate this residual directly: it has the layout, F_v = M v' - f(t, q, v, s) with
  // F_s = g(t, q, s). False for a model whose algebraic unknowns those methods cannot carry
  // (they then take the nested explicit form, solvers/semi_explicit_system.hpp).
  virtual bool second_order_methods_apply() const { return second_order_positions() > 0; }

  // Named output channels, bare names (e.g. "w1l_normal_force"); a name may still carry its
  // unit as "x [m]" (then output_units() reads it from there).
  virtual std::vector<std::string> output_names() const { return {}; }
  // One unit per channel ("N", "m/s^2", "-"); default: the "[unit]" part of each name, or "".
  virtual std::vector<std::string> output_units() const;
  // Figures of the model for a run's summary (sizes, counters); default: the size only.
  virtual std::vector<ModelFigure> model_figures() const;

  // Name of unknown i, for diagnostics ("y[i]" by default).
  virtual std::string variable_name(std::size_t i) const;

  // Initial time.
  virtual double initial_time() const { return 0.0; }

  // ---- Checked evaluations (the public front; see the protected do_...() below) -------------
  // F(t, y, y') -> res (all of length n).
  bool residual(double t, std::span<const double> y, std::span<const double> yp,
                std::span<double> res);
  // Values of J on jacobian_pattern(), in CSC order (values.size() == pattern nnz).
  bool jacobian(double t, std::span<const double> y, std::span<const double> yp, double cj,
                std::span<double> values);
  // Called by every solver before it reads jacobian_pattern() for a Jacobian evaluation at
  // (t, y): a model with moving coupling windows may move them here (and bump
  // pattern_revision()). Never called inside a residual evaluation.
  void prepare_jacobian(double t, std::span<const double> y);
  // Kind of every unknown (length n).
  void variable_kinds(std::span<VariableKind> kinds) const;
  // Guesses for y(t0), y'(t0). They need not be consistent for the algebraic components and
  // the derivatives: integrators offer IDACalcIC-like correction. A model with a discrete state
  // (e.g. an active contact set) resets it to the initial one here.
  void initial_guess(std::span<double> y0, std::span<double> yp0);
  // g (length num_roots()) at an accepted state; false is fatal (see above).
  bool roots(double t, std::span<const double> y, std::span<const double> yp,
             std::span<double> g) const;
  // Called at an event with the located state, which the model may modify.
  // direction[i] is +1 / -1 for a rising / falling g_i, 0 if g_i did not cross.
  EventAction handle_event(double t, std::span<double> y, std::span<double> yp,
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
  bool explicit_rhs(double t, std::span<const double> y, std::span<double> ydot);
  bool solve_algebraic(double t, std::span<double> y);
  // Channel values at (t, y, y') (length output_names().size()).
  void outputs(double t, std::span<const double> y, std::span<const double> yp,
               std::span<double> out) const;
  // Called by every solver after each accepted step (and after the initial-condition step)
  // with the accepted state. A model whose discrete state follows the solution (e.g. the
  // candidate contact points a root function watches) advances it here and only here, so
  // that roots() is a function of (t, y, y') and that state: event counts cannot depend on
  // how often a solver evaluates the roots.
  void step_completed(double t, std::span<const double> y, std::span<const double> yp);

 protected:
  // ---- What a model implements -------------------------------------------------------------
  virtual bool do_residual(double t, std::span<const double> y, std::span<const double> yp,
                           std::span<double> res) = 0;
  // Default: throws (has_jacobian() is false).
  virtual bool do_jacobian(double t, std::span<const double> y, std::span<const double> yp,
                           double cj, std::span<double> values);
  virtual void do_prepare_jacobian(double /*t*/, std::span<const double> /*y*/) {}
  virtual void do_variable_kinds(std::span<VariableKind> kinds) const = 0;
  virtual void do_initial_guess(std::span<double> y0, std::span<double> yp0) = 0;
  virtual bool do_roots(double t, std::span<const double> y, std::span<const double> yp,
                        std::span<double> g) const;
  virtual EventAction do_handle_event(double t, std::span<double> y, std::span<double> yp,
                                      std::span<const int> direction);
  virtual bool do_explicit_rhs(double t, std::span<const double> y, std::span<double> ydot);
  // Default: nothing to solve (true); a system with algebraic unknowns and an
  // explicit form must override it.
  virtual bool do_solve_algebraic(double t, std::span<double> y);
  virtual void do_outputs(double t, std::span<const double> y, std::span<const double> yp,
                          std::span<double> out) const;
  virtual void do_step_completed(double /*t*/, std::span<const double> /*y*/,
                                 std::span<const double> /*yp*/) {}
};

// Number of unknowns of each kind.
struct KindCounts {
  std::size_t differential = 0, algebraic = 0, index2 = 0;
};
KindCounts count_kinds(const DaeSystem& system);

}  // namespace railflex::model
