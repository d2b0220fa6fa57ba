peglab_study(dimensions SOURCES src/dimensions.cpp src/dimensions_report.cpp
             FIGURES dimensions_figures.py DEPENDS peglab::study_learning)
