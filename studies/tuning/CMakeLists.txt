peglab_study(tuning SOURCES src/tuning.cpp src/tuning_report.cpp DEPENDS peglab::study_learning)
