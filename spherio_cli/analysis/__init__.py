"""What a user looks at: tables and plots of the EOS, and (as they land) spectra, flow and HBT radii."""
