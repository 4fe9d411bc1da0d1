"""leafgrip.validation: studies that compare the analytic prediction with the simulation, case by
case: the study files (``study``), the runs and their metrics (``run``), the report folder that is
never lost (``reportdir``), the golden regression numbers (``golden``) and the study benchmark."""
