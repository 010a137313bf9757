omnilrf_add_library(core PUBLIC_DEPS Eigen3::Eigen)
