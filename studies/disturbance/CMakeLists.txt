peglab_study(disturbance SOURCES src/disturbance.cpp src/disturbance_report.cpp
             FIGURES disturbance_figures.py DEPENDS peglab::study_learning)
