#include "core/dynamics_factory.h"

#include "core/car_like.h"
#include "core/differential_drive.h"
#include "core/double_integrator.h"
#include "core/overloaded.h"
#include "core/single_integrator.h"
#include "core/unicycle.h"

namespace otaform::core {

std::unique_ptr<TrackingSystem> make_tracking_system(const DynamicsSpec& spec) {
  return std::visit(Overloaded{
                        [](const SingleIntegratorParams& p) -> std::unique_ptr<TrackingSystem> {
                          return std::make_unique<SingleIntegrator>(p);
                        },
                        [](const UnicycleParams& p) -> std::unique_ptr<TrackingSystem> {
                          return std::make_unique<Unicycle>(p);
                        },
                        [](const DoubleIntegratorParams& p) -> std::unique_ptr<TrackingSystem> {
                          return std::make_unique<DoubleIntegrator>(p);
                        },
                        [](const DifferentialDriveParams& p) -> std::unique_ptr<TrackingSystem> {
                          return std::make_unique<DifferentialDrive>(p);
                        },
                        [](const CarLikeParams& p) -> std::unique_ptr<TrackingSystem> {
                          return std::make_unique<CarLike>(p);
                        },
                    },
                    spec);
}

}  // namespace otaform::core
