# mtpsim::metrics: the statistics every metric is reported as (exact summaries, streaming accumulators).
# Stands on sim/core only; Eigen's FFT (unsupported/Eigen/FFT, kissfft inside) for the error spectrum.
add_library(mtpsim_metrics STATIC distribution.cpp streaming_stats.cpp mtp_error.cpp error_spectrum.cpp)
add_library(mtpsim::metrics ALIAS mtpsim_metrics)
target_link_libraries(mtpsim_metrics PUBLIC mtpsim::core nlohmann_json::nlohmann_json PRIVATE Eigen3::Eigen)
mtpsim_warnings(mtpsim_metrics)
