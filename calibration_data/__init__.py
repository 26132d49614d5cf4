"""calibration_data"""
