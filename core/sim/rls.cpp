#include "core/sim/rls.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

namespace mavrisk::sim {

RotorCapacityEstimator::RotorCapacityEstimator(const Airframe& airframe, const EstimationSettings& settings,
                                               double step_s, const RotorVector& thetaInitial)
    : m_(airframe.rotorCount()),
      rows_(settings.useThrust ? 4 : 3),
      settings_(settings),
      h_(step_s),
      lambda_(std::exp(-step_s / settings.memory_s)),
      alpha_(settings.filterTimeConstant_s > 0 ? step_s / (settings.filterTimeConstant_s + step_s) : 1.0),
      mass_kg_(airframe.mass_kg),
      inertia_kgm2_(airframe.inertia_kgm2),
      theta_(thetaInitial),
      estimate_(thetaInitial),
      prior_(thetaInitial) {
    const ActuationMatrix A = actuationMatrix(airframe);
    A_ = settings.useThrust ? Regressor(A) : Regressor(A.bottomRows<3>());
    // Hover squared speed with all rotors equal, to scale each row to O(1).
    const double hoverSpeedSquared = airframe.hoverThrust_N() / A.row(0).sum();
    rowScale_.resize(rows_);
    for (int k = 0; k < rows_; ++k) rowScale_[k] = std::max(A_.row(k).cwiseAbs().maxCoeff() * hoverSpeedSquared, 1e-12);
    rotorMomentumAxes_.resize(3, m_);
    for (int i = 0; i < m_; ++i)
        rotorMomentumAxes_.col(i) =
            -yawSign(airframe.rotors[i].spin) * airframe.rotorInertia_kgm2 * airframe.rotors[i].axis.normalized();
    R_ = Matrix::Identity(m_, m_) / settings.priorVariance;
    r_ = R_ * prior_;
    prevPhi_.setZero(rows_, m_);
    phiFiltered_.setZero(rows_, m_);
    prevTerm_.setZero(rows_);
    yFiltered_.setZero(rows_);
}

void RotorCapacityEstimator::update(const Eigen::Vector3d& w, const RotorVector& speed, double specificForceZ_mps2) {
    const Regressor phi = A_ * speed.cwiseAbs2().asDiagonal();  // eq. (36)
    // The non-derivative part of eq. (37), P x (J P), plus the rotors' gyroscopic term P x h;
    // the thrust row's output m a_z needs no derivative.
    Output term(rows_);
    const int t0 = rows_ - 3;
    if (t0) term[0] = mass_kg_ * specificForceZ_mps2;
    term.tail<3>() = w.cross(inertia_kgm2_.cwiseProduct(w) + rotorMomentumAxes_ * speed);
    if (!havePrevious_) {
        havePrevious_ = true;
        prevRates_ = w;
        prevTerm_ = term;
        prevPhi_ = phi;
        return;
    }
    // eq. (37) over one step, J dP/dt + P x J P = tau = Psi^r theta (35), by the trapezoid rule.
    Output y = 0.5 * (term + prevTerm_);
    y.tail<3>() += inertia_kgm2_.cwiseProduct(w - prevRates_) / h_;
    const Regressor avgPhi = 0.5 * (phi + prevPhi_);
    prevRates_ = w;
    prevTerm_ = term;
    prevPhi_ = phi;

    if (!filterPrimed_) {
        yFiltered_ = y;
        phiFiltered_ = avgPhi;
        filterPrimed_ = true;
    } else {
        yFiltered_ += alpha_ * (y - yFiltered_);
        phiFiltered_ += alpha_ * (avgPhi - phiFiltered_);
    }
    const Output yn = yFiltered_.cwiseQuotient(rowScale_);
    const Regressor Phi = rowScale_.cwiseInverse().asDiagonal() * phiFiltered_;

    // eq. (40) with forgetting, recursively in information form (see the header).
    const double priorWeight = (1 - lambda_) / settings_.priorVariance;
    R_ *= lambda_;
    R_.diagonal().array() += priorWeight;
    R_.noalias() += Phi.transpose() * Phi;
    r_ *= lambda_;
    r_ += priorWeight * prior_;
    r_.noalias() += Phi.transpose() * yn;
    theta_ = R_.llt().solve(r_);
    // Healthy rotors sit on the bound theta = 1: clipping the least-squares solution itself would
    // bias it, so only what the allocation uses is clipped.
    estimate_ = theta_.cwiseMax(0.0).cwiseMin(1.0);
}

}  // namespace mavrisk::sim
