# PNG plots and maps for the report, drawn with OpenCV (experiments/io stays free of it).
omnilrf_add_library(figures PUBLIC_DEPS omnilrf::core omnilrf::io ${OpenCV_LIBS})
