peglab_study(transfer SOURCES src/transfer.cpp src/transfer_report.cpp
             FIGURES transfer_figures.py
             DEPENDS peglab::study_learning peglab::study_landscape peglab::study_refinement)
