#include "render/lens_fit.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/Dense>

namespace mtp::render {

LensFit fit_radial(const std::vector<LensPair>& pairs, const glm::dvec2& centre, double r0, int terms) {
  if (terms < 1 || terms > 3) throw std::invalid_argument("fit_radial: terms must be 1, 2 or 3");
  if (!(r0 > 0)) throw std::invalid_argument("fit_radial: R0 must be > 0");
  if (pairs.size() < static_cast<std::size_t>(terms))
    throw std::invalid_argument("fit_radial: " + std::to_string(pairs.size()) + " pairs cannot fit " +
                                std::to_string(terms) + " coefficients");
  const auto n = static_cast<Eigen::Index>(pairs.size());
  Eigen::MatrixXd a(n, terms);
  Eigen::VectorXd b(n);
  std::vector<double> ru(pairs.size()), rd(pairs.size());
  LensFit fit;
  fit.terms = terms;
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    const LensPair& p = pairs[i];
    if (!std::isfinite(p.screen.x) || !std::isfinite(p.screen.y) || !std::isfinite(p.rendered.x) ||
        !std::isfinite(p.rendered.y))
      throw std::invalid_argument("fit_radial: pair " + std::to_string(i) + " is not finite");
    const glm::dvec2 s = (p.screen - centre) / r0, q = (p.rendered - centre) / r0;
    ru[i] = std::sqrt(s.x * s.x + s.y * s.y);
    rd[i] = std::sqrt(q.x * q.x + q.y * q.y);
    fit.r_max = std::max(fit.r_max, ru[i]);
    double pw = ru[i] * ru[i] * ru[i];  // r³, r⁵, r⁷
    for (int k = 0; k < terms; ++k, pw *= ru[i] * ru[i]) a(static_cast<Eigen::Index>(i), k) = pw;
    b(static_cast<Eigen::Index>(i)) = rd[i] - ru[i];
  }
  // Columns scaled to unit norm so that the rank decision does not depend on the radii's powers.
  Eigen::VectorXd scale(terms);
  for (int k = 0; k < terms; ++k) {
    scale(k) = a.col(k).norm();
    if (scale(k) > 0) a.col(k) /= scale(k);
  }
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(a);
  if (qr.rank() < terms)
    throw std::invalid_argument("fit_radial: the pairs determine only " + std::to_string(qr.rank()) + " of " +
                                std::to_string(terms) +
                                " coefficients (too few distinct radii away from the centre)");
  Eigen::VectorXd c = qr.solve(b);
  for (int k = 0; k < terms; ++k) c(k) /= scale(k);
  fit.model.c1 = c(0);
  fit.model.c2 = terms > 1 ? c(1) : 0.0;
  fit.model.c3 = terms > 2 ? c(2) : 0.0;
  double sum2 = 0;
  fit.residual_px.resize(pairs.size());
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    const double e = (fit.model(ru[i]) - rd[i]) * r0;
    fit.residual_px[i] = e;
    sum2 += e * e;
    fit.max_px = std::max(fit.max_px, std::abs(e));
  }
  fit.rms_px = std::sqrt(sum2 / static_cast<double>(pairs.size()));
  require_monotonic(fit.model, fit.r_max, "fit_radial: the fitted model");
  return fit;
}

}  // namespace mtp::render
