// Hyperpolicies and divergences: gradients against central differences, column
// independence, finite values; divergences also vanish between equal members.
#include <Eigen/Core>

#include "conformance/checks.hpp"
#include "conformance/finite_difference.hpp"
#include "core/count.hpp"
#include "pois/distribution.hpp"
#include "pois/divergence.hpp"
#include "pois/rng.hpp"

namespace pois::conformance {

CheckResults check_parameter_distribution(const ComponentMaker& maker, const CheckOptions& options) {
  CheckResults out;
  const Context context = test_context(Kind::parameter_distribution);
  const auto d = static_cast<Eigen::Index>(context.parameter_dim);
  constexpr Eigen::Index columns = 6;
  Rng rng = Rng::derive(options.seed, 0, 0, Rng::initialization);
  auto dist = maker.make_as<ParameterDistribution>(context);
  const auto nr = static_cast<Eigen::Index>(dist->parameter_count());

  Eigen::VectorXd rho;
  Eigen::MatrixXd thetas(d, columns);
  const char* sampling = "samples sized, finite and seeded";
  guarded_check(out, sampling, [&] {
    if (dist->dimension() != context.parameter_dim)
      return out.push_back(failed(sampling, "dimension() " + std::to_string(dist->dimension()) +
                                                " for parameter_dim " +
                                                std::to_string(context.parameter_dim)));
    Eigen::VectorXd theta0(d);
    for (Eigen::Index j = 0; j < d; ++j) theta0(j) = rng.normal();
    Eigen::VectorXd rho0 = dist->initial_parameters(theta0);
    if (rho0.size() != nr)
      return out.push_back(failed(sampling, "initial_parameters() has " + std::to_string(rho0.size()) +
                                                " values for parameter_count() " + std::to_string(nr)));
    rho = rho0;
    for (Eigen::Index j = 0; j < nr; ++j) rho(j) += 0.1 * rng.normal();
    for (Eigen::Index i = 0; i < columns; ++i) {
      Rng a = Rng::derive(options.seed, 0, static_cast<std::uint64_t>(i), Rng::parameters), b = a;
      Eigen::VectorXd x(d), y(d);
      dist->sample(rho, a, x);
      dist->sample(rho, b, y);
      if (auto diff = columns_differ(x, y))
        return out.push_back(failed(sampling, "the same generator state gave two samples: " + *diff));
      if (!all_finite(x)) return out.push_back(failed(sampling, "a sample is not finite"));
      thetas.col(i) = x;
    }
    Eigen::VectorXd mean(d);
    dist->mean(rho, mean);
    if (!all_finite(mean)) return out.push_back(failed(sampling, "mean() is not finite"));
    out.push_back(passed(sampling, std::to_string(columns) + " samples of dimension " + std::to_string(d)));
  });
  if (rho.size() != nr) return out;

  const char* gradient = "log-density gradient against central differences";
  guarded_check(out, gradient, [&] {
    Eigen::VectorXd c(columns);
    for (Eigen::Index i = 0; i < columns; ++i) c(i) = rng.normal();
    Eigen::VectorXd values(columns);
    dist->log_density(rho, thetas, values);
    if (!all_finite(values)) return out.push_back(failed(gradient, "log_density() not finite"));
    Eigen::VectorXd g = Eigen::VectorXd::Ones(nr);
    dist->log_density_gradient(rho, thetas, c, g);
    g.array() -= 1.0;
    auto f = [&](const Eigen::VectorXd& r) {
      Eigen::VectorXd v(columns);
      dist->log_density(r, thetas, v);
      return c.dot(v);
    };
    if (auto m = gradient_mismatch(f, rho, g, "rho")) return out.push_back(failed(gradient, *m));
    out.push_back(passed(gradient, "sum_i c_i log nu(theta_i) over " + std::to_string(columns) + " samples"));
  });

  const char* backward = "distribution_backward() against central differences";
  guarded_check(out, backward, [&] {
    const auto nd = static_cast<Eigen::Index>(dist->distribution_size());
    Eigen::VectorXd u(nd), params(nd);
    for (Eigen::Index i = 0; i < nd; ++i) u(i) = rng.normal();
    dist->distribution(rho, params);
    if (!all_finite(params)) return out.push_back(failed(backward, "distribution() not finite"));
    Eigen::VectorXd g = Eigen::VectorXd::Ones(nr);
    dist->distribution_backward(rho, u, g);
    g.array() -= 1.0;
    auto f = [&](const Eigen::VectorXd& r) {
      Eigen::VectorXd v(nd);
      dist->distribution(r, v);
      return u.dot(v);
    };
    if (auto m = gradient_mismatch(f, rho, g, "rho")) return out.push_back(failed(backward, *m));
    out.push_back(passed(backward, std::to_string(nd) + " distribution parameters"));
  });

  const char* columns_check = "each log-density from its own sample only";
  guarded_check(out, columns_check, [&] {
    Eigen::VectorXd batch(columns), single(1), perturbed(columns);
    dist->log_density(rho, thetas, batch);
    for (Eigen::Index i = 0; i < columns; ++i) {
      dist->log_density(rho, thetas.col(i), single);
      if (auto diff = columns_differ(batch.segment(i, 1), single))
        return out.push_back(
            failed(columns_check, "sample " + std::to_string(i) + " alone, then in a batch: " + *diff));
    }
    Eigen::MatrixXd other = thetas;
    other.col(0).array() += 0.5;
    dist->log_density(rho, other, perturbed);
    if (auto diff = columns_differ(batch.tail(columns - 1), perturbed.tail(columns - 1), 1))
      return out.push_back(failed(columns_check, "changing sample 0 changed another value: " + *diff));
    Eigen::VectorXd c = Eigen::VectorXd::Ones(columns), ga = Eigen::VectorXd::Zero(nr),
                    gb = Eigen::VectorXd::Zero(nr);
    c(0) = 0.0;
    dist->log_density_gradient(rho, thetas, c, ga);
    dist->log_density_gradient(rho, thetas.rightCols(columns - 1), c.tail(columns - 1), gb);
    if (auto diff = columns_differ(ga, gb))
      return out.push_back(
          failed(columns_check, "a zero coefficient's sample changed the gradient: " + *diff));
    out.push_back(passed(columns_check, "log_density() and its gradient per sample equal the batch's"));
  });
  return out;
}

CheckResults check_divergence(const ComponentMaker& maker, const CheckOptions& options) {
  CheckResults out;
  auto div = maker.make_as<Divergence>(test_context(Kind::divergence));
  if (div->family() != diagonal_gaussian) {
    out.push_back(failed("distribution layout known", "family \"" + std::string(div->family()) +
                                                          "\": the checker knows the layout of \"" +
                                                          std::string(diagonal_gaussian) + "\" only"));
    return out;
  }
  constexpr Eigen::Index dim = 3, rows = 2 * dim, columns = 5;
  Rng rng = Rng::derive(options.seed, 0, 0, Rng::initialization);
  // Members near each other, the target no wider than the behavioural in any coordinate,
  // where the divergence of every Renyi order is finite.
  Eigen::MatrixXd p(rows, columns), q(rows, columns);
  for (Eigen::Index t = 0; t < columns; ++t)
    for (Eigen::Index i = 0; i < dim; ++i) {
      q(i, t) = rng.normal();
      p(i, t) = q(i, t) + 0.5 * rng.normal();
      q(dim + i, t) = rng.uniform(-0.3, 0.3);
      p(dim + i, t) = q(dim + i, t) - rng.uniform(0.01, 0.2);
    }

  const char* values_check = "values finite, >= 0, and 0 between equal members";
  guarded_check(out, values_check, [&] {
    Eigen::VectorXd v(columns), w(columns), same(columns);
    Eigen::MatrixXd g(rows, columns);
    div->evaluate(p, q, v);
    div->evaluate_with_gradient(p, q, w, g);
    div->evaluate(q, q, same);
    if (!all_finite(v))
      return out.push_back(failed(values_check, "evaluate() not finite between near members"));
    if (auto diff = columns_differ(v, w))
      return out.push_back(failed(values_check, "evaluate() and evaluate_with_gradient() differ: " + *diff));
    if ((v.array() < 0.0).any())
      return out.push_back(failed(values_check, "a negative divergence: " + format_real(v.minCoeff())));
    if (!(same.cwiseAbs().maxCoeff() <= 1e-12))
      return out.push_back(failed(values_check, "D(q || q) = " + format_real(same.cwiseAbs().maxCoeff())));
    out.push_back(
        passed(values_check, std::to_string(columns) + " pairs in dimension " + std::to_string(dim)));
  });

  const char* gradient = "gradient in the target against central differences";
  guarded_check(out, gradient, [&] {
    Eigen::VectorXd v(columns), u(columns);
    for (Eigen::Index t = 0; t < columns; ++t) u(t) = rng.normal();
    Eigen::MatrixXd g(rows, columns);
    div->evaluate_with_gradient(p, q, v, g);
    const Eigen::VectorXd x = Eigen::Map<const Eigen::VectorXd>(p.data(), p.size());
    Eigen::VectorXd analytic(p.size());
    for (Eigen::Index t = 0; t < columns; ++t) analytic.segment(t * rows, rows) = u(t) * g.col(t);
    auto f = [&](const Eigen::VectorXd& flat) {
      const Eigen::Map<const Eigen::MatrixXd> pp(flat.data(), rows, columns);
      Eigen::VectorXd vv(columns);
      div->evaluate(pp, q, vv);
      return u.dot(vv);
    };
    if (auto m = gradient_mismatch(f, x, analytic, "entry (column-major) of p"))
      return out.push_back(failed(gradient, *m));
    out.push_back(passed(gradient, count(p.size(), "entry", "entries") + " of the target"));
  });

  const char* columns_check = "each value from its own pair only";
  guarded_check(out, columns_check, [&] {
    Eigen::VectorXd batch(columns), single(1), perturbed(columns);
    div->evaluate(p, q, batch);
    for (Eigen::Index t = 0; t < columns; ++t) {
      div->evaluate(p.col(t), q.col(t), single);
      if (auto diff = columns_differ(batch.segment(t, 1), single))
        return out.push_back(
            failed(columns_check, "pair " + std::to_string(t) + " alone, then in a batch: " + *diff));
    }
    Eigen::MatrixXd other = p;
    other.col(0).array() += 0.2;
    div->evaluate(other, q, perturbed);
    if (auto diff = columns_differ(batch.tail(columns - 1), perturbed.tail(columns - 1), 1))
      return out.push_back(failed(columns_check, "changing pair 0 changed another value: " + *diff));
    Eigen::MatrixXd ga(rows, columns), gb(rows, columns);
    Eigen::VectorXd va(columns), vb(columns);
    div->evaluate_with_gradient(p, q, va, ga);
    div->evaluate_with_gradient(other, q, vb, gb);
    if (auto diff = columns_differ(ga.rightCols(columns - 1), gb.rightCols(columns - 1), 1))
      return out.push_back(
          failed(columns_check, "changing pair 0 changed another gradient column: " + *diff));
    out.push_back(passed(columns_check, "values and gradients per pair equal the batch's"));
  });
  return out;
}

}  // namespace pois::conformance
