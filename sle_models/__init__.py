"""sle_models"""
