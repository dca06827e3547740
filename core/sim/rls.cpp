#include "core/sim/rls.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

namespace mavrisk::sim {

const char* regressorSpeedsName(RegressorSpeeds s) { return s == RegressorSpeeds::Expected ? "expected" : "measured"; }

RotorCapacityEstimator::RotorCapacityEstimator(const Airframe& airframe, const EstimationSettings& settings,
                                               double step_s, const RotorVector& thetaInitial,
                                               const EstimatorPlantModel& model)
    : m_(airframe.rotorCount()),
      rows_(settings.useThrust ? 4 : 3),
      settings_(settings),
      h_(step_s),
      lambda_(std::exp(-step_s / settings.memory_s)),
      alpha_(settings.filterTimeConstant_s > 0 ? step_s / (settings.filterTimeConstant_s + step_s) : 1.0),
      mass_kg_(airframe.mass_kg),
      inertia_kgm2_(airframe.inertia_kgm2),
      accelerationTorque_(model.rotorAccelerationTorque),
      lagFactor_(model.motorTimeConstant_s > 0 ? -std::expm1(-step_s / model.motorTimeConstant_s) : 1.0),
      theta_(thetaInitial),
      estimate_(thetaInitial),
      prior_(thetaInitial) {
    const ActuationMatrix A = actuationMatrix(airframe);
    A_ = settings.useThrust ? Regressor(A) : Regressor(A.bottomRows<3>());
    // Hover squared speed with all rotors equal, to scale each row to O(1).
    const double hoverSpeedSquared = airframe.hoverThrust_N() / A.row(0).sum();
    rowScale_.resize(rows_);
    for (int k = 0; k < rows_; ++k) rowScale_[k] = std::max(A_.row(k).cwiseAbs().maxCoeff() * hoverSpeedSquared, 1e-12);
    // Work in the normalised regression throughout: rows of A and the outputs divided by the scale.
    for (int k = 0; k < rows_; ++k) A_.row(k) /= rowScale_[k];
    rotorMomentumAxes_.resize(3, m_);
    omegaMax_.resize(m_);
    for (int i = 0; i < m_; ++i) omegaMax_[i] = airframe.rotors[i].omegaMax_radps;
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

namespace {

// x = R^{-1} r by a Cholesky factor of R's lower triangle (L overwritten). N > 0 fixes the size at
// compile time (unrolled for the common rotor counts); N = 0 uses n.
template <int N, typename Mat, typename Vec>
bool choleskySolve(const Mat& R, const Vec& r, Mat& L, Vec& x, Vec& invDiag, int n) {
    const int size = N > 0 ? N : n;
    L = R;
    for (int j = 0; j < size; ++j) {
        double d = L(j, j);
        for (int k = 0; k < j; ++k) d -= L(j, k) * L(j, k);
        if (!(d > 0)) return false;
        d = std::sqrt(d);
        const double inv = 1.0 / d;
        L(j, j) = d;
        invDiag[j] = inv;
        for (int i = j + 1; i < size; ++i) {
            double v = L(i, j);
            for (int k = 0; k < j; ++k) v -= L(i, k) * L(j, k);
            L(i, j) = v * inv;
        }
    }
    for (int i = 0; i < size; ++i) {  // L z = r
        double v = r[i];
        for (int k = 0; k < i; ++k) v -= L(i, k) * x[k];
        x[i] = v * invDiag[i];
    }
    for (int i = size - 1; i >= 0; --i) {  // L^T x = z
        double v = x[i];
        for (int k = i + 1; k < size; ++k) v -= L(k, i) * x[k];
        x[i] = v * invDiag[i];
    }
    return true;
}

}  // namespace

bool RotorCapacityEstimator::solveCholesky() {
    invDiag_.resize(m_);
    switch (m_) {
        case 4:
            return choleskySolve<4>(R_, r_, L_, theta_, invDiag_, m_);
        case 6:
            return choleskySolve<6>(R_, r_, L_, theta_, invDiag_, m_);
        case 8:
            return choleskySolve<8>(R_, r_, L_, theta_, invDiag_, m_);
        default:
            return choleskySolve<0>(R_, r_, L_, theta_, invDiag_, m_);
    }
}

void RotorCapacityEstimator::commanded(const RotorVector& speedRef) {
    if (settings_.regressorSpeeds != RegressorSpeeds::Expected || !expectedPrimed_) return;
    // The exact first-order lag solution over one step with the reference held (plant: RK4).
    expected_ += lagFactor_ * (speedRef.cwiseMax(0.0).cwiseMin(omegaMax_) - expected_);
}

void RotorCapacityEstimator::update(const Eigen::Vector3d& w, const RotorVector& speed, double specificForceZ_mps2) {
    if (!expectedPrimed_) {
        expected_ = speed;
        expectedPrimed_ = true;
    }
    const RotorVector& regressorSpeed = settings_.regressorSpeeds == RegressorSpeeds::Expected ? expected_ : speed;
    const Regressor phi = A_ * regressorSpeed.cwiseAbs2().asDiagonal();  // eq. (36), rows normalised
    // The non-derivative part of eq. (37), P x (J P), plus the rotors' gyroscopic term P x h;
    // the thrust row's output m a_z needs no derivative.
    Output term(rows_);
    const int t0 = rows_ - 3;
    if (t0) term[0] = mass_kg_ * specificForceZ_mps2;
    term.tail<3>() = w.cross(inertia_kgm2_.cwiseProduct(w) + rotorMomentumAxes_ * speed);
    term = term.cwiseQuotient(rowScale_);
    if (!havePrevious_) {
        havePrevious_ = true;
        prevRates_ = w;
        prevSpeed_ = speed;
        prevTerm_ = term;
        prevPhi_ = phi;
        return;
    }
    // eq. (37) over one step, J dP/dt + P x (J P + h) + dh/dt = tau = Psi^r theta (35), by the
    // trapezoid rule (the mean of dh/dt over the step is its difference quotient).
    Output y = 0.5 * (term + prevTerm_);
    Eigen::Vector3d dMomentum = inertia_kgm2_.cwiseProduct(w - prevRates_);
    if (accelerationTorque_) dMomentum += rotorMomentumAxes_ * (speed - prevSpeed_);
    y.tail<3>() += (dMomentum / h_).cwiseQuotient(rowScale_.tail<3>());
    const Regressor avgPhi = 0.5 * (phi + prevPhi_);
    prevRates_ = w;
    prevSpeed_ = speed;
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
    const Output& yn = yFiltered_;
    const Regressor& Phi = phiFiltered_;

    // eq. (40) with forgetting, recursively in information form (see the header). Plain loops:
    // at these sizes (m <= 24, at most 4 rows) they beat the general product kernels by far.
    const double priorWeight = (1 - lambda_) / settings_.priorVariance;
    for (int j = 0; j < m_; ++j) {
        for (int i = j; i < m_; ++i) {  // lower triangle only
            double v = lambda_ * R_(i, j);
            for (int k = 0; k < rows_; ++k) v += Phi(k, i) * Phi(k, j);
            R_(i, j) = v;
        }
        R_(j, j) += priorWeight;
        double v = lambda_ * r_[j] + priorWeight * prior_[j];
        for (int k = 0; k < rows_; ++k) v += Phi(k, j) * yn[k];
        r_[j] = v;
    }
    if (!solveCholesky()) theta_ = R_.selfadjointView<Eigen::Lower>().ldlt().solve(r_);  // never expected: R >= I/p0
    // Healthy rotors sit on the bound theta = 1: clipping the least-squares solution itself would
    // bias it, so only what the allocation uses is clipped.
    estimate_ = theta_.cwiseMax(0.0).cwiseMin(1.0);
}

}  // namespace mavrisk::sim
