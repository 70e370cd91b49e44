"""The application layer: the command line (``cli``, ``cli_files``) and the paper
reproduction (``reproduce``, ``paper_report``)."""
