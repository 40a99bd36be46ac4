# pgdvio_report: sources are added here as the stage is built.
