#pragma once
/// \file
/// Fusion of colocated stationary agents (§4.1.2): several sensors at one location become one
/// combined sensor whose variance is that of the estimate z̄ of the object's property.
///   - Maximum likelihood, known property w = w̄ (4.5-4.16): z̄ = Λ z, Λ = 1ᵀR⁻¹ / (1ᵀR⁻¹1),
///     σ²_z̄ = 1 / (1ᵀR⁻¹1).
///   - Maximum a posteriori, Gaussian property w ~ N(w̄, σ_w²) (4.17-4.23):
///     z̄ = (w̄ + σ_w² 1ᵀR⁻¹z) / (1 + σ_w² 1ᵀR⁻¹1), σ²_z̄ = σ_w² / (1 + σ_w² 1ᵀR⁻¹1).
/// The seed prints tr(R⁻¹) for 1ᵀR⁻¹1 in (4.14)-(4.23); the two agree for independent sensors
/// (diagonal R) only, and 1ᵀR⁻¹1 is what (4.8)-(4.9) give for a general R (docs/seed-notes.md).

#include <Eigen/Core>

namespace vigil::placement {

enum class Estimator {
  kMle,  ///< maximum likelihood (known property), §4.1.2.1
  kMap,  ///< maximum a posteriori (Gaussian property), §4.1.2.2
};

/// 1ᵀR⁻¹1: the information of the colocated sensors (= tr(R⁻¹) = Σ 1/σ_j² when independent).
double SensorInformation(const Eigen::MatrixXd& r);

/// Λ of (4.10)/(4.15): the weights of the maximum likelihood estimate z̄ = Λ z.
Eigen::RowVectorXd MleWeights(const Eigen::MatrixXd& r);
/// z̄ of (4.5)/(4.14).
double MleEstimate(const Eigen::MatrixXd& r, const Eigen::VectorXd& z);
/// σ²_z̄ = Λ R Λᵀ = 1 / (1ᵀR⁻¹1), (4.12)/(4.16).
double MleVariance(const Eigen::MatrixXd& r);

/// z̄ of (4.19) for prior mean w̄ = `w_mean` and variance σ_w² = `w_var`.
double MapEstimate(const Eigen::MatrixXd& r, const Eigen::VectorXd& z, double w_mean, double w_var);
/// σ²_z̄ = Λ R̃ Λᵀ = σ_w² / (1 + σ_w² 1ᵀR⁻¹1), (4.21)-(4.23).
double MapVariance(const Eigen::MatrixXd& r, double w_var);

/// The variance of the combined sensor for `estimator` (MleVariance or MapVariance).
double FusedVariance(Estimator estimator, const Eigen::MatrixXd& r, double w_var);

}  // namespace vigil::placement
